#include "cotrack/io/mcap_writer.hpp"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "cotrack/error.hpp"
#include "cotrack/io/staged_directory.hpp"

namespace cotrack {
namespace {

// Opcodes (mcap.dev/spec, "Records").
enum Op : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kStatistics = 0x0B,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

constexpr char kMagic[8] = {'\x89', 'M', 'C', 'A', 'P', '0', '\r', '\n'};

/// Little-endian serialization of the specification's field types into a byte string.
class Fields {
 public:
  Fields& u8(std::uint8_t v) { return put(v, 1); }
  Fields& u16(std::uint16_t v) { return put(v, 2); }
  Fields& u32(std::uint32_t v) { return put(v, 4); }
  Fields& u64(std::uint64_t v) { return put(v, 8); }
  /// String, and uint32 length-prefixed Bytes: the length, then the bytes.
  Fields& str(const std::string& s) {
    u32(checked_u32(s.size()));
    out_ += s;
    return *this;
  }
  /// Bytes with no prefix (a message's data, up to the end of its record).
  Fields& raw(const std::string& s) {
    out_ += s;
    return *this;
  }
  /// A Map or an Array: the uint32 byte length of the serialized entries, then them.
  Fields& prefixed(const Fields& entries) {
    u32(checked_u32(entries.out_.size()));
    out_ += entries.out_;
    return *this;
  }
  const std::string& bytes() const noexcept { return out_; }

 private:
  static std::uint32_t checked_u32(std::size_t n) {
    if (n > 0xFFFFFFFFu) throw std::length_error("an MCAP string, map or array above 4 GiB");
    return static_cast<std::uint32_t>(n);
  }
  Fields& put(std::uint64_t v, int bytes) {
    for (int i = 0; i < bytes; ++i) out_.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
    return *this;
  }
  std::string out_;
};

/// <opcode><content length: uint64><content>
std::string record(Op op, const Fields& content) {
  Fields r;
  r.u8(op).u64(content.bytes().size()).raw(content.bytes());
  return r.bytes();
}

std::string map_of(const std::map<std::string, std::string>& m) {
  Fields entries;
  for (const auto& [k, v] : m) entries.str(k).str(v);
  Fields f;
  f.prefixed(entries);
  return f.bytes();
}

}  // namespace

std::filesystem::path staged_output_path(const std::string& file, const StagedDirectory& staged) {
  namespace fs = std::filesystem;
  const fs::path f(file);
  if (fs::weakly_canonical(fs::absolute(f).parent_path()) == fs::weakly_canonical(fs::absolute(staged.target())))
    return staged.file(f.filename().string());
  return f;
}

std::uint32_t crc32(std::span<const std::uint8_t> bytes) noexcept {
  boost::crc_32_type crc;
  crc.process_bytes(bytes.data(), bytes.size());
  return crc.checksum();
}

McapWriter::McapWriter(std::filesystem::path path, McapOptions options, std::string key)
    : path_(std::move(path)),
      temporary_(path_.string() + ".tmp-" + std::to_string(::getpid())),
      key_(std::move(key)),
      options_(std::move(options)) {
  if (options_.chunk_size == 0) throw std::invalid_argument("McapWriter: chunk_size must be positive");
  if (!path_.parent_path().empty()) {
    std::error_code ec;
    std::filesystem::create_directories(path_.parent_path(), ec);
  }
  file_ = std::fopen(temporary_.c_str(), "wb");
  if (!file_)
    throw InputError({StagedDirectory::as_committed(path_).string(), 0, key_},
                     std::string("cannot open for writing: ") + std::strerror(errno));
  emit(std::string(kMagic, sizeof kMagic));
  Fields header;
  header.str(options_.profile).str(options_.library);
  emit(record(kHeader, header));
}

McapWriter::~McapWriter() {
  if (file_) {  // not closed: leave nothing behind
    std::fclose(file_);
    std::remove(temporary_.c_str());
  }
}

void McapWriter::fail(const std::string& why) {
  if (file_) std::fclose(file_);
  file_ = nullptr;
  std::remove(temporary_.c_str());
  throw InputError({StagedDirectory::as_committed(path_).string(), 0, key_}, why);
}

void McapWriter::emit(const std::string& bytes) {
  if (std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size())
    fail(std::string("write failed: ") + std::strerror(errno));
  crc_.process_bytes(bytes.data(), bytes.size());
  offset_ += bytes.size();
}

void McapWriter::append_record(const std::string& r) {
  if (!options_.chunked) {
    emit(r);
    return;
  }
  chunk_records_ += r;
}

std::uint16_t McapWriter::add_schema(const std::string& name, const std::string& encoding, const std::string& data) {
  if (closed_ || !file_) throw std::logic_error("McapWriter: add_schema after close");
  if (schemas_.size() >= 0xFFFF) throw std::length_error("McapWriter: more than 65535 schemas");
  const auto id = static_cast<std::uint16_t>(schemas_.size() + 1);
  schemas_.push_back({id, name, encoding, data});
  Fields f;
  f.u16(id).str(name).str(encoding).str(data);
  append_record(record(kSchema, f));
  return id;
}

std::uint16_t McapWriter::add_channel(std::uint16_t schema_id, const std::string& topic,
                                      const std::string& message_encoding,
                                      const std::map<std::string, std::string>& metadata) {
  if (closed_ || !file_) throw std::logic_error("McapWriter: add_channel after close");
  if (schema_id > schemas_.size()) throw std::invalid_argument("McapWriter: no schema " + std::to_string(schema_id));
  if (channels_.size() >= 0xFFFF) throw std::length_error("McapWriter: more than 65535 channels");
  // Channel ids count from 1 too: 0 is valid in the specification, but some readers take it
  // for "none".
  const auto id = static_cast<std::uint16_t>(channels_.size() + 1);
  channels_.push_back({id, schema_id, topic, message_encoding, metadata, 0});
  Fields f;
  f.u16(id).u16(schema_id).str(topic).str(message_encoding).raw(map_of(metadata));
  append_record(record(kChannel, f));
  return id;
}

void McapWriter::write(std::uint16_t channel, std::uint64_t log_time_ns, std::uint64_t publish_time_ns,
                       std::span<const std::uint8_t> data) {
  if (closed_ || !file_) throw std::logic_error("McapWriter: write after close");
  if (channel == 0 || channel > channels_.size())
    throw std::invalid_argument("McapWriter: no channel " + std::to_string(channel));
  Channel& c = channels_[channel - 1];
  if (c.messages > 0xFFFFFFFFu) throw std::length_error("McapWriter: a channel's sequence passed 2^32");
  Fields f;
  f.u16(channel).u32(static_cast<std::uint32_t>(c.messages)).u64(log_time_ns).u64(publish_time_ns);
  f.raw(std::string(reinterpret_cast<const char*>(data.data()), data.size()));
  const std::string r = record(kMessage, f);
  if (options_.chunked) {
    chunk_index_[channel].emplace_back(log_time_ns, chunk_records_.size());
    chunk_start_ = chunk_has_messages_ ? std::min(chunk_start_, log_time_ns) : log_time_ns;
    chunk_end_ = chunk_has_messages_ ? std::max(chunk_end_, log_time_ns) : log_time_ns;
    chunk_has_messages_ = true;
  }
  append_record(r);
  ++c.messages;
  first_time_ = message_count_ == 0 ? log_time_ns : std::min(first_time_, log_time_ns);
  last_time_ = message_count_ == 0 ? log_time_ns : std::max(last_time_, log_time_ns);
  ++message_count_;
  if (options_.chunked && chunk_records_.size() >= options_.chunk_size) flush_chunk();
}

void McapWriter::flush_chunk() {
  if (chunk_records_.empty()) return;
  const std::uint64_t chunk_offset = offset_;
  const auto* records = reinterpret_cast<const std::uint8_t*>(chunk_records_.data());
  Fields f;
  f.u64(chunk_has_messages_ ? chunk_start_ : 0)
      .u64(chunk_has_messages_ ? chunk_end_ : 0)
      .u64(chunk_records_.size())
      .u32(crc32({records, chunk_records_.size()}))
      .str("")  // no compression
      .u64(chunk_records_.size())
      .raw(chunk_records_);
  const std::string chunk = record(kChunk, f);
  emit(chunk);
  ChunkIndex index{chunk_has_messages_ ? chunk_start_ : 0, chunk_has_messages_ ? chunk_end_ : 0, chunk_offset,
                   chunk.size(), {}, 0, chunk_records_.size()};
  // One Message Index per channel in the chunk, its entries in log-time order (a stable
  // sort: messages of equal time keep the order they were written in).
  const std::uint64_t indexes_start = offset_;
  for (auto& [channel, entries] : chunk_index_) {
    std::stable_sort(entries.begin(), entries.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    Fields pairs;
    for (const auto& [t, off] : entries) pairs.u64(t).u64(off);
    Fields mi;
    mi.u16(channel).prefixed(pairs);
    index.message_index_offsets[channel] = offset_;
    emit(record(kMessageIndex, mi));
  }
  index.message_index_length = offset_ - indexes_start;
  chunk_indexes_.push_back(std::move(index));
  chunk_records_.clear();
  chunk_index_.clear();
  chunk_has_messages_ = false;
}

void McapWriter::close() {
  if (closed_) return;
  if (!file_) throw std::logic_error("McapWriter: close after a failed write");
  if (options_.chunked) flush_chunk();
  // Data End: the CRC of every byte so far, from the leading magic on.
  {
    Fields f;
    f.u32(crc_.checksum());
    emit(record(kDataEnd, f));
  }
  // The summary, grouped by opcode; the footer's CRC starts here.
  crc_.reset();
  const std::uint64_t summary_start = offset_;
  struct Group {
    Op op;
    std::uint64_t start, length;
  };
  std::vector<Group> groups;
  auto group = [&](Op op, auto&& write_records) {
    const std::uint64_t start = offset_;
    write_records();
    if (offset_ > start) groups.push_back({op, start, offset_ - start});
  };
  group(kSchema, [&] {
    for (const Schema& s : schemas_) {
      Fields f;
      f.u16(s.id).str(s.name).str(s.encoding).str(s.data);
      emit(record(kSchema, f));
    }
  });
  group(kChannel, [&] {
    for (const Channel& c : channels_) {
      Fields f;
      f.u16(c.id).u16(c.schema_id).str(c.topic).str(c.message_encoding).raw(map_of(c.metadata));
      emit(record(kChannel, f));
    }
  });
  group(kChunkIndex, [&] {
    for (const ChunkIndex& ci : chunk_indexes_) {
      Fields offsets;
      for (const auto& [channel, off] : ci.message_index_offsets) offsets.u16(channel).u64(off);
      Fields f;
      f.u64(ci.start_time)
          .u64(ci.end_time)
          .u64(ci.chunk_offset)
          .u64(ci.chunk_length)
          .prefixed(offsets)
          .u64(ci.message_index_length)
          .str("")
          .u64(ci.records_size)   // compressed size: the records as they are
          .u64(ci.records_size);  // uncompressed size
      emit(record(kChunkIndex, f));
    }
  });
  group(kStatistics, [&] {
    Fields counts;
    for (const Channel& c : channels_) counts.u16(c.id).u64(c.messages);
    Fields f;
    f.u64(message_count_)
        .u16(static_cast<std::uint16_t>(schemas_.size()))
        .u32(static_cast<std::uint32_t>(channels_.size()))
        .u32(0)  // attachments
        .u32(0)  // metadata
        .u32(static_cast<std::uint32_t>(chunk_indexes_.size()))
        .u64(message_count_ ? first_time_ : 0)
        .u64(message_count_ ? last_time_ : 0)
        .prefixed(counts);
    emit(record(kStatistics, f));
  });
  const std::uint64_t summary_offset_start = offset_;
  for (const Group& g : groups) {
    Fields f;
    f.u8(g.op).u64(g.start).u64(g.length);
    emit(record(kSummaryOffset, f));
  }
  // Footer: its CRC covers the summary, the summary offsets and the footer up to and
  // including summary_offset_start (its opcode and length too).
  Fields head;
  head.u8(kFooter).u64(8 + 8 + 4).u64(summary_start).u64(summary_offset_start);
  emit(head.bytes());
  Fields tail;
  tail.u32(crc_.checksum()).raw(std::string(kMagic, sizeof kMagic));
  emit(tail.bytes());
  closed_ = true;
  const bool ok = std::fclose(file_) == 0;
  file_ = nullptr;
  if (!ok || std::rename(temporary_.c_str(), path_.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    std::remove(temporary_.c_str());
    throw InputError({StagedDirectory::as_committed(path_).string(), 0, key_}, "write failed: " + why);
  }
}

}  // namespace cotrack
