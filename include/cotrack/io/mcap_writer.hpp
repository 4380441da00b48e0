#pragma once
// A writer of MCAP files (format version 0, the published specification at mcap.dev/spec),
// written here from the specification: the records cotrack needs and nothing else.
//
// The file, in order:
//
//   magic  0x89 'M' 'C' 'A' 'P' '0' '\r' '\n'
//   Header (0x01)          profile, library
//   data section           Schema (0x03) and Channel (0x04) records, each before the first
//                          message on it, then the messages (0x05): unchunked, straight in the
//                          data section; chunked, inside Chunk records (0x06, compression ""),
//                          each followed by one Message Index (0x07) per channel it holds
//   Data End (0x0F)        CRC-32 of every byte from the file's start up to this record
//   summary section        the Schemas, the Channels, the Chunk Indexes (0x08, chunked only)
//                          and one Statistics record (0x0B), grouped by opcode
//   summary offsets        one Summary Offset (0x0E) per group above
//   Footer (0x02)          summary_start, summary_offset_start, and the CRC-32 of every byte
//                          from the summary's start up to and including summary_offset_start
//   magic
//
// Every record is <opcode: uint8><content length: uint64><content>; integers little-endian; a
// String and the Schema's data are a uint32 byte length then the bytes; a Map and an Array a
// uint32 byte length then the entries. A Message Index holds (log_time, offset) pairs, the
// offset counted from the start of the chunk's records; a Chunk Index's message index
// offsets are counted from the start of the file. CRC-32 is the ISO-HDLC one (zlib's,
// Boost.CRC's crc_32_type): reflected polynomial 0xEDB88320, initial value and final xor
// 0xFFFFFFFF. The chunks carry the CRC of their records.
//
// The file appears whole or not at all: it is written under a temporary name beside `path`
// and renamed onto it by close(); a writer destroyed without close() (an exception, Ctrl-C)
// removes the temporary. Memory stays flat for long recordings: a chunk is written once its
// records reach `chunk_size` bytes; only the summary (the schemas, channels, one index entry
// per chunk) is kept until close().

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <map>
#include <span>
#include <string>
#include <vector>

#include <boost/crc.hpp>

namespace cotrack {

struct McapOptions {
  std::string profile;   ///< the Header's profile, e.g. "ros2" (empty: none)
  std::string library;   ///< the Header's library: who wrote the file
  bool chunked = true;   ///< messages in uncompressed chunks with indexes; false: in the data section
  std::size_t chunk_size = std::size_t{1} << 20;  ///< a chunk is closed once its records reach this many bytes
};

class McapWriter {
 public:
  /// Opens the temporary beside `path`; InputError naming the file (key `key`, e.g. "--mcap")
  /// when it cannot be written.
  McapWriter(std::filesystem::path path, McapOptions options, std::string key = "--mcap");
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;
  ~McapWriter();

  /// A new schema (ids 1, 2, …); its record goes into the data section (the open chunk) now.
  std::uint16_t add_schema(const std::string& name, const std::string& encoding, const std::string& data);
  /// A new channel (ids 1, 2, …) on `schema_id` (0: none); `metadata` in key order.
  std::uint16_t add_channel(std::uint16_t schema_id, const std::string& topic, const std::string& message_encoding,
                            const std::map<std::string, std::string>& metadata);
  /// One message on `channel`; its sequence is the channel's count of messages so far (0, 1, …).
  /// std::invalid_argument for a channel not added.
  void write(std::uint16_t channel, std::uint64_t log_time_ns, std::uint64_t publish_time_ns,
             std::span<const std::uint8_t> data);

  /// Writes the last chunk, the data end, the summary and the footer, and renames the file
  /// into place (InputError naming the file if that fails). Nothing may be written after.
  void close();

  std::uint64_t messages() const noexcept { return message_count_; }
  const std::filesystem::path& path() const noexcept { return path_; }

 private:
  struct Schema {
    std::uint16_t id;
    std::string name, encoding, data;
  };
  struct Channel {
    std::uint16_t id, schema_id;
    std::string topic, message_encoding;
    std::map<std::string, std::string> metadata;
    std::uint64_t messages = 0;
  };
  struct ChunkIndex {
    std::uint64_t start_time, end_time, chunk_offset, chunk_length;
    std::map<std::uint16_t, std::uint64_t> message_index_offsets;
    std::uint64_t message_index_length, records_size;
  };

  void emit(const std::string& bytes);           // to the file, counted and CRC'd
  void append_record(const std::string& record);  // to the open chunk, or the file unchunked
  void flush_chunk();
  void fail(const std::string& why);

  std::filesystem::path path_;
  std::string temporary_;
  std::string key_;
  McapOptions options_;
  std::FILE* file_ = nullptr;
  std::uint64_t offset_ = 0;     // bytes written to the file
  boost::crc_32_type crc_;       // of the bytes written since the last restart (file start, summary start)
  std::vector<Schema> schemas_;
  std::vector<Channel> channels_;
  // the open chunk
  std::string chunk_records_;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_index_;
  std::uint64_t chunk_start_ = 0, chunk_end_ = 0;
  bool chunk_has_messages_ = false;
  std::vector<ChunkIndex> chunk_indexes_;
  std::uint64_t message_count_ = 0;
  std::uint64_t first_time_ = 0, last_time_ = 0;
  bool closed_ = false;
};

class StagedDirectory;

/// Where a command that stages its output folder writes a file the user named (`--mcap FILE`):
/// FILE itself, or, when FILE is in that folder, the same name in its staging copy — the commit
/// that renames the staging folder onto the output folder would otherwise replace it.
std::filesystem::path staged_output_path(const std::string& file, const StagedDirectory& staged);

/// The CRC-32 (ISO-HDLC, as zlib's crc32) of `bytes`.
std::uint32_t crc32(std::span<const std::uint8_t> bytes) noexcept;

}  // namespace cotrack
