// MCAP writer and reader: golden bytes for the file's frame, round trips of every record through
// lfc's reader, and the independent reader (@mcap/core, mcap_core.hpp) on chunked files: zstd
// chunks, message and chunk indexes, statistics, summary offsets, metadata, a file of many
// chunks and an indexed seek into the middle of a long one.
#include "lfc/mcap/mcap.hpp"
#include "mcap_core.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <iterator>
#include <unistd.h>

namespace lfc::mcap {
namespace {

std::string temp_path(const char* name) { return "/tmp/lfc_test_" + std::to_string(::getpid()) + "_" + name; }

std::vector<std::uint8_t> bytes_of(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_bytes(const std::string& path, const std::vector<std::uint8_t>& b, std::size_t n) {
  std::ofstream o(path, std::ios::binary | std::ios::trunc);
  o.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(n));
}

/// What read() refuses the file with ("no error" when it reads it).
std::string read_error(const std::string& path) {
  try {
    (void)read(path);
  } catch (const McapError& e) {
    return e.what();
  }
  return "no error";
}

std::uint64_t u64_at(const std::vector<std::uint8_t>& b, std::size_t at) {
  std::uint64_t v = 0;
  for (std::size_t i = 0; i < 8; ++i) v |= static_cast<std::uint64_t>(b[at + i]) << (8 * i);
  return v;
}

WriterOptions stored_chunks() {
  WriterOptions o;
  o.compression = Compression::kNone;
  return o;
}

/// A file of `n` messages on two channels, one every 1 ms from t0 (log time), 200-byte payloads.
void write_long(const std::string& p, int n, std::uint64_t t0, WriterOptions o = {}) {
  Writer w(p, o);
  const auto s = w.add_schema("geometry_msgs/msg/Point", "ros2idl", "struct Point { double x; };");
  const auto a = w.add_channel(s, "/a", "cdr", {{"offered_qos_profiles", "[]"}});
  const auto b = w.add_channel(s, "/b", "cdr", {{"offered_qos_profiles", "[]"}});
  w.add_metadata("lfc", {{"version", "test"}, {"vehicle", "v1"}});
  std::vector<std::uint8_t> d(200, 0);
  d[1] = 1;  // CDR little-endian encapsulation
  for (int i = 0; i < n; ++i) {
    d[4] = static_cast<std::uint8_t>(i);
    w.write_message(i % 2 == 0 ? a : b, static_cast<std::uint32_t>(i), t0 + static_cast<std::uint64_t>(i) * 1'000'000,
                    0, d.data(), d.size());
  }
  w.close();
}

TEST(Mcap, FileStartsAndEndsWithMagicHeaderAndFooterWithSummaryOffsets) {
  const std::string p = temp_path("golden.mcap");
  {
    WriterOptions o;
    o.library = "lfc-x";
    Writer w(p, o);
    w.close();
  }
  const auto b = bytes_of(p);
  const std::vector<std::uint8_t> magic = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};
  ASSERT_GT(b.size(), 16u);
  EXPECT_TRUE(std::equal(magic.begin(), magic.end(), b.begin()));
  EXPECT_TRUE(std::equal(magic.begin(), magic.end(), b.end() - 8));
  // Header: op 0x01, length 4+4 ("ros2") + 4+5 ("lfc-x") = 17.
  EXPECT_EQ(b[8], 0x01);
  EXPECT_EQ(b[9], 17);
  EXPECT_EQ(std::string(b.begin() + 21, b.begin() + 25), "ros2");
  EXPECT_EQ(std::string(b.begin() + 29, b.begin() + 34), "lfc-x");
  // Footer is the last record: op 0x02, length 20, then summary start and summary offset start,
  // both inside the file and in that order; the summary CRC is set.
  const std::size_t footer = b.size() - 8 - 20 - 9;
  EXPECT_EQ(b[footer], 0x02);
  const std::uint64_t summary = u64_at(b, footer + 9), offsets = u64_at(b, footer + 17);
  EXPECT_GT(summary, 0u);
  EXPECT_GT(offsets, summary);
  EXPECT_LT(offsets, footer);
  EXPECT_EQ(b[offsets], 0x0E) << "a SummaryOffset record";
  EXPECT_NE(u64_at(b, footer + 25) & 0xffffffffu, 0u);
  std::remove(p.c_str());
}

TEST(Mcap, RoundTripsSchemasChannelsMetadataAndMessagesThroughZstdChunks) {
  const std::string p = temp_path("rt.mcap");
  {
    Writer w(p);
    const auto s = w.add_schema("geometry_msgs/msg/Point", "ros2idl", "struct Point { double x; };");
    const auto c0 = w.add_channel(s, "/a", "cdr", {{"k", "v"}});
    const auto c1 = w.add_channel(s, "/b", "cdr");
    w.add_metadata("lfc", {{"version", "1.2.3"}});
    const std::uint8_t d[] = {0, 1, 0, 0, 42};
    w.write_message(c0, 1, 100, 90, d, sizeof d);
    w.write_message(c1, 1, 200, 190, d, 4);
    w.write_message(c0, 2, 300, 290, d, sizeof d);
    EXPECT_EQ(w.message_count(), 3u);
    w.close();
  }
  const File f = read(p);
  EXPECT_EQ(f.profile, "ros2");
  EXPECT_TRUE(f.has_summary);
  EXPECT_EQ(f.chunks, 1u);
  EXPECT_EQ(f.chunk_compressions.at("zstd"), 1u);
  ASSERT_EQ(f.schemas.size(), 1u);
  EXPECT_EQ(f.schemas.at(1).name, "geometry_msgs/msg/Point");
  EXPECT_EQ(f.schemas.at(1).data, "struct Point { double x; };");
  ASSERT_EQ(f.channels.size(), 2u);
  EXPECT_EQ(f.channels.at(0).topic, "/a");
  EXPECT_EQ(f.channels.at(0).metadata.at("k"), "v");
  ASSERT_EQ(f.metadata.size(), 1u);
  EXPECT_EQ(f.metadata[0].name, "lfc");
  EXPECT_EQ(f.metadata[0].entries.at("version"), "1.2.3");
  ASSERT_EQ(f.messages.size(), 3u);
  EXPECT_EQ(f.messages[2].log_time_ns, 300u);
  EXPECT_EQ(f.messages[2].publish_time_ns, 290u);
  EXPECT_EQ(f.messages[2].sequence, 2u);
  EXPECT_EQ(f.messages[2].data.back(), 42);
  EXPECT_EQ(f.messages[1].data.size(), 4u);
  std::remove(p.c_str());
}

TEST(Mcap, StoredChunksRoundTripAndAMessageOnAnUnknownChannelIsRefused) {
  const std::string p = temp_path("stored.mcap");
  write_long(p, 10, 1000, stored_chunks());
  const File f = read(p);
  EXPECT_EQ(f.chunk_compressions.at(""), 1u);
  EXPECT_EQ(f.messages.size(), 10u);
  Writer w(temp_path("bad.mcap"));
  const std::uint8_t d[] = {0};
  try {
    w.write_message(3, 0, 0, 0, d, 1);
    FAIL() << "expected McapError";
  } catch (const McapError& e) {
    EXPECT_NE(std::string(e.what()).find("channel 3, which was not added"), std::string::npos) << e.what();
  }
  std::remove(p.c_str());
  std::remove(temp_path("bad.mcap").c_str());
}

TEST(Mcap, ChunksCloseAtTheirSizeAndEveryMessageIsReadBackInOrder) {
  const std::string p = temp_path("many.mcap");
  WriterOptions o;
  o.chunk_size_bytes = 16 * 1024;
  write_long(p, 2000, 5'000'000'000ULL, o);
  const File f = read(p);
  EXPECT_GE(f.chunks, 20u) << "2000 x 231 bytes in 16 KiB chunks";
  ASSERT_EQ(f.messages.size(), 2000u);
  for (std::size_t i = 0; i < f.messages.size(); ++i) {
    ASSERT_EQ(f.messages[i].sequence, i);
    ASSERT_EQ(f.messages[i].data[4], static_cast<std::uint8_t>(i));
  }
  std::remove(p.c_str());
}

TEST(Mcap, TruncatedFileIsRefusedByName) {
  const std::string p = temp_path("trunc.mcap");
  write_long(p, 10, 0);
  const auto b = bytes_of(p);
  ASSERT_GT(b.size(), 3u);
  write_bytes(p, b, b.size() - 3);  // cut the tail
  EXPECT_NE(read_error(p).find("truncated MCAP file"), std::string::npos) << read_error(p);
  std::remove(p.c_str());
}

TEST(Mcap, ACorruptChunkIsRefusedByItsCrc) {
  const std::string p = temp_path("crc.mcap");
  write_long(p, 10, 0, stored_chunks());
  auto b = bytes_of(p);
  // The first message's payload byte 4 ("i") sits inside the stored chunk: flip it.
  const std::vector<std::uint8_t> payload_start = {0, 1, 0, 0, 0, 0};
  const auto at = std::search(b.begin() + 8, b.end(), payload_start.begin(), payload_start.end());
  ASSERT_NE(at, b.end());
  at[4] ^= 0xff;
  write_bytes(p, b, b.size());
  EXPECT_NE(read_error(p).find("chunk CRC mismatch"), std::string::npos) << read_error(p);
  std::remove(p.c_str());
}

TEST(Mcap, AnUnwritableFolderIsNamedWithTheReason) {
  try {
    Writer w("/proc/lfc-no-such-dir/x.mcap");
    FAIL() << "expected McapError";
  } catch (const McapError& e) {
    EXPECT_NE(std::string(e.what()).find("/proc/lfc-no-such-dir/x.mcap: cannot open for writing: No such file"),
              std::string::npos)
        << e.what();
  }
}

TEST(Mcap, AFullDiskIsAnErrorNamingTheByteAndTheReason) {
  // /dev/full: every write fails with ENOSPC, as on a full disk.
  Writer w("/dev/full", [] {
    WriterOptions o;
    o.chunk_size_bytes = 1;
    return o;
  }());
  const auto s = w.add_schema("t", "ros2idl", "x");
  const auto c = w.add_channel(s, "/a", "cdr");
  const std::uint8_t d[] = {0, 1, 0, 0};
  try {
    w.write_message(c, 0, 0, 0, d, sizeof d);  // closes a chunk at once: written and flushed
    w.close();
    FAIL() << "expected McapError";
  } catch (const McapError& e) {
    EXPECT_NE(std::string(e.what()).find("/dev/full: write failed at byte"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("No space left on device"), std::string::npos) << e.what();
  }
}

// --- the independent reader ---------------------------------------------------------------------

TEST(McapCore, ReadsAChunkedFileThroughItsIndexesWithStatisticsAndMetadata) {
  const std::string p = temp_path("core.mcap");
  WriterOptions o;
  o.chunk_size_bytes = 8 * 1024;
  write_long(p, 600, 1'000'000'000ULL, o);
  const test::Facts f = test::mcap_core_read(p);
  ASSERT_EQ(f.exit_code, 0) << f.out;
  const auto chunks = f.all("chunks");
  ASSERT_EQ(chunks.size(), 1u) << f.out;
  EXPECT_EQ(chunks[0][1], "zstd");
  EXPECT_GT(std::stoi(chunks[0][0]), 1) << "more than one chunk";
  const auto stats = f.all("stats");
  ASSERT_EQ(stats.size(), 1u) << f.out;
  EXPECT_EQ(stats[0][0], "600");
  EXPECT_EQ(stats[0][3], chunks[0][0]) << "statistics count every chunk";
  const auto indexed = f.all("indexed");
  ASSERT_EQ(indexed.size(), 1u) << f.out;
  EXPECT_EQ(indexed[0][0], chunks[0][0]) << "one chunk index per chunk";
  EXPECT_EQ(indexed[0][1], "5") << "summary offsets: schema, channel, statistics, chunk index, metadata index groups";
  EXPECT_EQ(indexed[0][2], "600") << "every message read through the message indexes";
  const auto meta = f.all("metadata");
  ASSERT_EQ(meta.size(), 1u) << f.out;
  EXPECT_EQ(meta[0], (std::vector<std::string>{"lfc", "vehicle=v1", "version=test"}));
  std::remove(p.c_str());
}

TEST(McapCore, SeeksIntoTheMiddleOfALongFileThroughTheChunkIndexes) {
  const std::string p = temp_path("seek.mcap");
  WriterOptions o;
  o.chunk_size_bytes = 32 * 1024;
  const std::uint64_t t0 = 1'700'000'000'000'000'000ULL;
  write_long(p, 20000, t0, o);  // 20 s at 1 kHz, about 140 chunks
  // 2 s from the 10th second: messages 10000..12000, both ends included.
  const std::uint64_t a = t0 + 10'000'000'000ULL, b = t0 + 12'000'000'000ULL;
  const test::Facts f = test::mcap_core_read(p, "--seek " + std::to_string(a) + " " + std::to_string(b));
  ASSERT_EQ(f.exit_code, 0) << f.out;
  const auto seek = f.all("seek");
  ASSERT_EQ(seek.size(), 1u) << f.out;
  EXPECT_EQ(seek[0][2], "2001") << "every message of the range, none outside it";
  const auto indexed = f.all("indexed");
  ASSERT_EQ(indexed.size(), 1u);
  const int chunks = std::stoi(indexed[0][0]), overlapping = std::stoi(seek[0][3]);
  EXPECT_GT(chunks, 100);
  EXPECT_LT(overlapping, chunks / 5) << "the range touches few chunks: a seek, not a scan";
  std::remove(p.c_str());
}

}  // namespace
}  // namespace lfc::mcap
