// io/mcap_writer.hpp against the MCAP specification's record layouts, read back by a parser
// of this test's own; every CRC is checked against zlib's crc32 (linked by tests/io/extra.cmake)
// or against values Python's zlib.crc32 gave for the same bytes, never against the writer's.

#include <gtest/gtest.h>
#include <unistd.h>
#include <zlib.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <string>
#include <vector>

#include "cotrack/error.hpp"
#include "cotrack/io/mcap_writer.hpp"

namespace cotrack {
namespace {

namespace fs = std::filesystem;
using Bytes = std::vector<std::uint8_t>;

fs::path temp_dir() {
  const fs::path d = fs::temp_directory_path() / ("cotrack-mcap-test-" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

// The folder goes when the test program ends.
struct RemoveTempDir : ::testing::Environment {
  void TearDown() override { fs::remove_all(temp_dir()); }
};
const ::testing::Environment* const kCleanup = ::testing::AddGlobalTestEnvironment(new RemoveTempDir);

Bytes read_all(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return Bytes(std::istreambuf_iterator<char>(in), {});
}

std::uint32_t zlib_crc(const Bytes& b, std::size_t from, std::size_t to) {
  return static_cast<std::uint32_t>(::crc32(0L, b.data() + from, static_cast<uInt>(to - from)));
}

/// Little-endian fields from a position, as the specification lays them out.
struct Cursor {
  const Bytes& b;
  std::size_t at;
  std::uint64_t uint(int n) {
    if (at + static_cast<std::size_t>(n) > b.size()) throw std::out_of_range("past the end");
    std::uint64_t v = 0;
    for (int i = 0; i < n; ++i) v |= std::uint64_t{b[at + static_cast<std::size_t>(i)]} << (8 * i);
    at += static_cast<std::size_t>(n);
    return v;
  }
  std::uint8_t u8() { return static_cast<std::uint8_t>(uint(1)); }
  std::uint16_t u16() { return static_cast<std::uint16_t>(uint(2)); }
  std::uint32_t u32() { return static_cast<std::uint32_t>(uint(4)); }
  std::uint64_t u64() { return uint(8); }
  std::string str() {
    const std::uint32_t n = u32();
    std::string s(b.begin() + static_cast<std::ptrdiff_t>(at), b.begin() + static_cast<std::ptrdiff_t>(at + n));
    at += n;
    return s;
  }
};

struct Record {
  std::uint8_t op;
  std::size_t start;    // of the opcode
  std::size_t content;  // of the content
  std::uint64_t length;
  std::size_t end() const { return content + length; }
};

/// The records of b[from, to).
std::vector<Record> records(const Bytes& b, std::size_t from, std::size_t to) {
  std::vector<Record> out;
  Cursor c{b, from};
  while (c.at < to) {
    Record r{};
    r.start = c.at;
    r.op = c.u8();
    r.length = c.u64();
    r.content = c.at;
    c.at += r.length;
    out.push_back(r);
  }
  EXPECT_EQ(c.at, to) << "records overrun their section";
  return out;
}

const Bytes kMagic{0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};

Bytes payload(std::initializer_list<int> v) {
  Bytes b;
  for (int x : v) b.push_back(static_cast<std::uint8_t>(x));
  return b;
}

TEST(McapWriter, Crc32IsZlibsOnTheCheckString) {
  // The CRC-32/ISO-HDLC check value of "123456789" (the catalogue's and zlib's).
  const std::string s = "123456789";
  EXPECT_EQ(crc32({reinterpret_cast<const std::uint8_t*>(s.data()), s.size()}), 0xCBF43926u);
}

// An unchunked file, byte by byte: its layout, and the CRCs Python's zlib.crc32 gives for
// its data section and its summary (computed once on these exact bytes; any change to the
// layout changes them).
TEST(McapWriter, UnchunkedFileHasTheSpecificationsLayoutAndKnownCrcs) {
  const fs::path file = temp_dir() / "unchunked.mcap";
  {
    McapWriter w(file, McapOptions{"ros2", "cotrack test", false});
    const std::uint16_t s = w.add_schema("pkg/msg/T", "ros2msg", "int32 a\n");
    const std::uint16_t c = w.add_channel(s, "/t", "cdr", {{"k", "v"}});
    EXPECT_EQ(s, 1);
    EXPECT_EQ(c, 1);
    w.write(c, 1000, 900, payload({0, 1, 0, 0, 7, 0, 0, 0}));
    w.write(c, 2000, 1900, payload({0, 1, 0, 0, 9, 0, 0, 0}));
    w.close();
  }
  const Bytes b = read_all(file);
  ASSERT_GE(b.size(), 16u);
  EXPECT_EQ(Bytes(b.begin(), b.begin() + 8), kMagic);
  EXPECT_EQ(Bytes(b.end() - 8, b.end()), kMagic);

  // The footer: its opcode and fixed length 20 right before the trailing magic.
  const std::size_t footer = b.size() - 8 - (1 + 8 + 20);
  Cursor f{b, footer};
  EXPECT_EQ(f.u8(), 0x02);
  EXPECT_EQ(f.u64(), 20u);
  const std::uint64_t summary_start = f.u64();
  const std::uint64_t summary_offset_start = f.u64();
  const std::uint32_t summary_crc = f.u32();

  const std::vector<Record> data = records(b, 8, summary_start);
  ASSERT_EQ(data.size(), 6u);
  EXPECT_EQ(data[0].op, 0x01);  // Header
  {
    Cursor c{b, data[0].content};
    EXPECT_EQ(c.str(), "ros2");
    EXPECT_EQ(c.str(), "cotrack test");
  }
  EXPECT_EQ(data[1].op, 0x03);  // Schema
  {
    Cursor c{b, data[1].content};
    EXPECT_EQ(c.u16(), 1);
    EXPECT_EQ(c.str(), "pkg/msg/T");
    EXPECT_EQ(c.str(), "ros2msg");
    EXPECT_EQ(c.str(), "int32 a\n");
    EXPECT_EQ(c.at, data[1].end());
  }
  EXPECT_EQ(data[2].op, 0x04);  // Channel
  {
    Cursor c{b, data[2].content};
    EXPECT_EQ(c.u16(), 1);
    EXPECT_EQ(c.u16(), 1);
    EXPECT_EQ(c.str(), "/t");
    EXPECT_EQ(c.str(), "cdr");
    EXPECT_EQ(c.u32(), 4u + 1 + 4 + 1);  // the map's byte length: "k", "v"
    EXPECT_EQ(c.str(), "k");
    EXPECT_EQ(c.str(), "v");
    EXPECT_EQ(c.at, data[2].end());
  }
  for (int m = 0; m < 2; ++m) {
    const Record& r = data[3 + static_cast<std::size_t>(m)];
    EXPECT_EQ(r.op, 0x05);
    EXPECT_EQ(r.length, 2u + 4 + 8 + 8 + 8);
    Cursor c{b, r.content};
    EXPECT_EQ(c.u16(), 1);
    EXPECT_EQ(c.u32(), static_cast<std::uint32_t>(m));  // sequence
    EXPECT_EQ(c.u64(), m == 0 ? 1000u : 2000u);         // log time
    EXPECT_EQ(c.u64(), m == 0 ? 900u : 1900u);          // publish time
    EXPECT_EQ(Bytes(b.begin() + static_cast<std::ptrdiff_t>(c.at), b.begin() + static_cast<std::ptrdiff_t>(r.end())),
              payload({0, 1, 0, 0, m == 0 ? 7 : 9, 0, 0, 0}));
  }
  EXPECT_EQ(data[5].op, 0x0F);  // Data End
  EXPECT_EQ(data[5].length, 4u);
  const std::uint32_t data_crc = (Cursor{b, data[5].content}.u32());
  EXPECT_EQ(data_crc, zlib_crc(b, 0, data[5].start));
  EXPECT_EQ(data_crc, 0xA49242A7u);  // Python: zlib.crc32(file[:data_end])
  EXPECT_EQ(summary_crc, zlib_crc(b, summary_start, footer + 1 + 8 + 8 + 8));
  EXPECT_EQ(summary_crc, 0x147D2E10u);  // Python: zlib.crc32(file[summary_start:footer + 25])

  // The summary: schema, channel, statistics (no chunks), grouped; then one offset per group.
  const std::vector<Record> summary = records(b, summary_start, summary_offset_start);
  ASSERT_EQ(summary.size(), 3u);
  EXPECT_EQ(summary[0].op, 0x03);
  EXPECT_EQ(summary[1].op, 0x04);
  EXPECT_EQ(summary[2].op, 0x0B);
  // The summary's copies are the data section's records, byte for byte.
  EXPECT_EQ(Bytes(b.begin() + static_cast<std::ptrdiff_t>(summary[0].start), b.begin() + static_cast<std::ptrdiff_t>(summary[0].end())),
            Bytes(b.begin() + static_cast<std::ptrdiff_t>(data[1].start), b.begin() + static_cast<std::ptrdiff_t>(data[1].end())));
  EXPECT_EQ(Bytes(b.begin() + static_cast<std::ptrdiff_t>(summary[1].start), b.begin() + static_cast<std::ptrdiff_t>(summary[1].end())),
            Bytes(b.begin() + static_cast<std::ptrdiff_t>(data[2].start), b.begin() + static_cast<std::ptrdiff_t>(data[2].end())));
  {
    Cursor c{b, summary[2].content};
    EXPECT_EQ(c.u64(), 2u);    // messages
    EXPECT_EQ(c.u16(), 1);     // schemas
    EXPECT_EQ(c.u32(), 1u);    // channels
    EXPECT_EQ(c.u32(), 0u);    // attachments
    EXPECT_EQ(c.u32(), 0u);    // metadata
    EXPECT_EQ(c.u32(), 0u);    // chunks
    EXPECT_EQ(c.u64(), 1000u); // first log time
    EXPECT_EQ(c.u64(), 2000u); // last
    EXPECT_EQ(c.u32(), 10u);   // the map: one (uint16, uint64)
    EXPECT_EQ(c.u16(), 1);
    EXPECT_EQ(c.u64(), 2u);
    EXPECT_EQ(c.at, summary[2].end());
  }
  const std::vector<Record> offsets = records(b, summary_offset_start, footer);
  ASSERT_EQ(offsets.size(), 3u);
  for (std::size_t g = 0; g < 3; ++g) {
    EXPECT_EQ(offsets[g].op, 0x0E);
    Cursor c{b, offsets[g].content};
    EXPECT_EQ(c.u8(), summary[g].op);
    EXPECT_EQ(c.u64(), summary[g].start);
    EXPECT_EQ(c.u64(), summary[g].end() - summary[g].start);
  }
}

// A chunked file of three channels over several chunks: every chunk's CRC is zlib's of its
// records, every message index points at the messages of its channel in the chunk, every
// chunk index at its chunk and message indexes, and the statistics count what was written.
TEST(McapWriter, ChunkedFileIndexesEveryMessage) {
  const fs::path file = temp_dir() / "chunked.mcap";
  std::map<std::uint16_t, std::vector<std::uint64_t>> written;  // channel → log times
  {
    McapWriter w(file, McapOptions{"ros2", "cotrack test", true, 200});
    const std::uint16_t s = w.add_schema("pkg/msg/T", "ros2msg", "int32 a\n");
    std::vector<std::uint16_t> ch;
    for (int i = 0; i < 3; ++i) ch.push_back(w.add_channel(s, "/t" + std::to_string(i), "cdr", {}));
    for (int j = 0; j < 40; ++j) {
      const std::uint16_t c = ch[static_cast<std::size_t>(j % 3)];
      // Not in time order within a channel: the index is sorted, the records are not.
      const std::uint64_t t = 1'000'000u * static_cast<std::uint64_t>(j) + (j % 2 ? 0u : 500'000u);
      w.write(c, t, t, payload({0, 1, 0, 0, j, 0, 0, 0}));
      written[c].push_back(t);
    }
    EXPECT_EQ(w.messages(), 40u);
    w.close();
  }
  const Bytes b = read_all(file);
  const std::size_t footer = b.size() - 8 - 29;
  Cursor f{b, footer + 9};
  const std::uint64_t summary_start = f.u64();
  const std::uint64_t summary_offset_start = f.u64();
  EXPECT_EQ(f.u32(), zlib_crc(b, summary_start, footer + 25));

  std::vector<Record> data = records(b, 8, summary_start);
  ASSERT_EQ(data.back().op, 0x0F);
  EXPECT_EQ((Cursor{b, data.back().content}.u32()), zlib_crc(b, 0, data.back().start));

  struct SeenChunk {
    std::size_t start, length;
    std::map<std::uint16_t, std::size_t> index_at;
    std::size_t indexes_length = 0;
  };
  std::vector<SeenChunk> chunks;
  std::map<std::uint16_t, std::vector<std::uint64_t>> indexed;
  std::size_t messages = 0;
  for (std::size_t i = 1; i + 1 < data.size(); ++i) {
    ASSERT_EQ(data[i].op, 0x06) << "record " << i;
    Cursor c{b, data[i].content};
    const std::uint64_t start_time = c.u64(), end_time = c.u64(), uncompressed = c.u64();
    const std::uint32_t crc = c.u32();
    EXPECT_EQ(c.str(), "");
    const std::uint64_t size = c.u64();
    EXPECT_EQ(size, uncompressed);
    const std::size_t recs = c.at;
    EXPECT_EQ(recs + size, data[i].end());
    EXPECT_EQ(crc, zlib_crc(b, recs, recs + size));
    std::map<std::size_t, std::pair<std::uint16_t, std::uint64_t>> message_at;  // offset in chunk → (channel, time)
    std::uint64_t lo = UINT64_MAX, hi = 0;
    for (const Record& r : records(b, recs, recs + size)) {
      if (r.op != 0x05) {
        EXPECT_TRUE(r.op == 0x03 || r.op == 0x04);
        continue;
      }
      Cursor m{b, r.content};
      const std::uint16_t channel = m.u16();
      m.u32();
      const std::uint64_t t = m.u64();
      message_at[r.start - recs] = {channel, t};
      lo = std::min(lo, t), hi = std::max(hi, t);
      ++messages;
    }
    EXPECT_EQ(start_time, lo);
    EXPECT_EQ(end_time, hi);
    SeenChunk seen{data[i].start, data[i].end() - data[i].start, {}, 0};
    // The message indexes right after it, one per channel it holds.
    std::size_t j = i + 1;
    std::map<std::uint16_t, int> in_chunk;
    for (const auto& [off, ct] : message_at) ++in_chunk[ct.first];
    for (; j + 1 < data.size() && data[j].op == 0x07; ++j) {
      Cursor m{b, data[j].content};
      const std::uint16_t channel = m.u16();
      seen.index_at[channel] = data[j].start;
      seen.indexes_length += data[j].end() - data[j].start;
      const std::uint32_t bytes = m.u32();
      EXPECT_EQ(bytes % 16, 0u);
      EXPECT_EQ(static_cast<int>(bytes / 16), in_chunk[channel]);
      std::uint64_t previous = 0;
      for (std::uint32_t e = 0; e < bytes / 16; ++e) {
        const std::uint64_t t = m.u64(), off = m.u64();
        EXPECT_GE(t, previous) << "index in log-time order";
        previous = t;
        ASSERT_TRUE(message_at.count(off)) << "an index entry points at no message";
        EXPECT_EQ(message_at[off].first, channel);
        EXPECT_EQ(message_at[off].second, t);
        indexed[channel].push_back(t);
      }
    }
    EXPECT_EQ(seen.index_at.size(), in_chunk.size());
    chunks.push_back(seen);
    i = j - 1;
  }
  EXPECT_EQ(messages, 40u);
  EXPECT_GT(chunks.size(), 3u) << "200-byte chunks: the 40 messages span several";
  for (auto& [c, times] : written) {
    std::sort(times.begin(), times.end());
    std::sort(indexed[c].begin(), indexed[c].end());
    EXPECT_EQ(indexed[c], times) << "channel " << c;
  }

  // The summary's chunk indexes, one per chunk, and the statistics.
  const std::vector<Record> summary = records(b, summary_start, summary_offset_start);
  std::vector<Record> chunk_indexes;
  for (const Record& r : summary)
    if (r.op == 0x08) chunk_indexes.push_back(r);
  ASSERT_EQ(chunk_indexes.size(), chunks.size());
  for (std::size_t k = 0; k < chunks.size(); ++k) {
    Cursor c{b, chunk_indexes[k].content};
    c.u64(), c.u64();
    EXPECT_EQ(c.u64(), chunks[k].start);
    EXPECT_EQ(c.u64(), chunks[k].length);
    const std::uint32_t map_bytes = c.u32();
    std::map<std::uint16_t, std::size_t> at;
    for (std::uint32_t e = 0; e < map_bytes / 10; ++e) {
      const std::uint16_t ch = c.u16();
      at[ch] = c.u64();
    }
    EXPECT_EQ(at, chunks[k].index_at);
    EXPECT_EQ(c.u64(), chunks[k].indexes_length);
    EXPECT_EQ(c.str(), "");
    const std::uint64_t compressed = c.u64(), uncompressed = c.u64();
    EXPECT_EQ(compressed, uncompressed);
    EXPECT_EQ(c.at, chunk_indexes[k].end());
  }
  const Record& stats = summary.back();
  ASSERT_EQ(stats.op, 0x0B);
  Cursor c{b, stats.content};
  EXPECT_EQ(c.u64(), 40u);
  EXPECT_EQ(c.u16(), 1);
  EXPECT_EQ(c.u32(), 3u);
  c.u32(), c.u32();
  EXPECT_EQ(c.u32(), chunks.size());
  EXPECT_EQ(c.u64(), 500'000u);      // j = 0
  EXPECT_EQ(c.u64(), 39'000'000u);   // j = 39
}

TEST(McapWriter, AWriterNotClosedLeavesNoFile) {
  const fs::path dir = temp_dir() / "unclosed";
  fs::create_directories(dir);
  {
    McapWriter w(dir / "x.mcap", McapOptions{"ros2", "t", true});
    const std::uint16_t s = w.add_schema("a", "ros2msg", "");
    w.write(w.add_channel(s, "/a", "cdr", {}), 1, 1, payload({1, 2, 3}));
  }
  EXPECT_TRUE(fs::is_empty(dir)) << "neither the file nor its temporary is left";
}

TEST(McapWriter, AnUnwritableFileIsAnInputErrorNamingIt) {
  const fs::path blocker = temp_dir() / "a-file";
  std::ofstream(blocker) << "x";
  try {
    McapWriter w(blocker / "run.mcap", McapOptions{});
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("run.mcap"), std::string::npos) << e.what();
    EXPECT_EQ(e.where().key, "--mcap");
  }
}

TEST(McapWriter, AMessageOnAChannelNotAddedIsRefused) {
  McapWriter w(temp_dir() / "refused.mcap", McapOptions{});
  EXPECT_THROW(w.write(1, 0, 0, payload({})), std::invalid_argument);
  EXPECT_THROW(w.add_channel(3, "/x", "cdr", {}), std::invalid_argument);
}

}  // namespace
}  // namespace cotrack
