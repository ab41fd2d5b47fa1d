// MCAP writer and reader: golden bytes for the file's frame and a round trip of every record.
#include "lfc/dds/mcap.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <iterator>
#include <unistd.h>

namespace lfc::dds {
namespace {

std::string temp_path(const char* name) { return "/tmp/lfc_test_" + std::to_string(::getpid()) + "_" + name; }

std::vector<std::uint8_t> bytes_of(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(Mcap, FileStartsAndEndsWithMagicAndHeaderRecord) {
  const std::string p = temp_path("golden.mcap");
  {
    McapWriter w(p);
    w.close();
  }
  const auto b = bytes_of(p);
  const std::vector<std::uint8_t> magic = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};
  ASSERT_GT(b.size(), 16u);
  EXPECT_TRUE(std::equal(magic.begin(), magic.end(), b.begin()));
  EXPECT_TRUE(std::equal(magic.begin(), magic.end(), b.end() - 8));
  // Header: op 0x01, length 4+4 ("ros2") + 4+9 ("lfc-topic") = 21.
  EXPECT_EQ(b[8], 0x01);
  EXPECT_EQ(b[9], 21);
  EXPECT_EQ(std::string(b.begin() + 21, b.begin() + 25), "ros2");
  // Footer is the last record: op 0x02, length 20, before the magic.
  EXPECT_EQ(b[b.size() - 8 - 20 - 9], 0x02);
  std::remove(p.c_str());
}

TEST(Mcap, RoundTripsSchemasChannelsAndMessages) {
  const std::string p = temp_path("rt.mcap");
  {
    McapWriter w(p);
    const auto s = w.add_schema("geometry_msgs/msg/Point", "ros2idl", "struct Point { double x; };");
    const auto c0 = w.add_channel(s, "rt/a", "cdr", {{"k", "v"}});
    const auto c1 = w.add_channel(s, "rt/b", "cdr");
    const std::uint8_t d[] = {0, 1, 0, 0, 42};
    w.write_message(c0, 1, 100, 90, d, sizeof d);
    w.write_message(c1, 1, 200, 190, d, 4);
    w.write_message(c0, 2, 300, 290, d, sizeof d);
    EXPECT_EQ(w.message_count(), 3u);
    w.close();
  }
  const McapFile f = read_mcap(p);
  EXPECT_EQ(f.profile, "ros2");
  ASSERT_EQ(f.schemas.size(), 1u);
  EXPECT_EQ(f.schemas.at(1).name, "geometry_msgs/msg/Point");
  EXPECT_EQ(f.schemas.at(1).data, "struct Point { double x; };");
  ASSERT_EQ(f.channels.size(), 2u);
  EXPECT_EQ(f.channels.at(0).topic, "rt/a");
  EXPECT_EQ(f.channels.at(0).metadata.at("k"), "v");
  ASSERT_EQ(f.messages.size(), 3u);
  EXPECT_EQ(f.messages[2].log_time_ns, 300u);
  EXPECT_EQ(f.messages[2].publish_time_ns, 290u);
  EXPECT_EQ(f.messages[2].sequence, 2u);
  EXPECT_EQ(f.messages[2].data.back(), 42);
  EXPECT_EQ(f.messages[1].data.size(), 4u);
  std::remove(p.c_str());
}

TEST(Mcap, TruncatedFileIsRefusedByName) {
  const std::string p = temp_path("trunc.mcap");
  {
    McapWriter w(p);
    w.close();
  }
  const auto b = bytes_of(p);
  ASSERT_GT(b.size(), 3u);
  {
    std::ofstream o(p, std::ios::binary | std::ios::trunc);
    o.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size() - 3));  // cut the tail
  }
  try {
    (void)read_mcap(p);
    FAIL() << "expected McapError";
  } catch (const McapError& e) {
    EXPECT_NE(std::string(e.what()).find("truncated MCAP file"), std::string::npos) << e.what();
  }
  std::remove(p.c_str());
}

}  // namespace
}  // namespace lfc::dds
