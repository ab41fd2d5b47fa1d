// Proves the vcan harness is real: frames cross between lfc::can::Socket and can-utils on vcan0.
// Label vcan: runs where vcan0 exists (natively or inside the QEMU guest of scripts/vcan-run).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <iterator>
#include <string>

#include "lfc/can/socketcan.hpp"
#include "vcan_util.hpp"

namespace {

using lfc::can::test::Capture;

TEST(VcanHarness, FrameSentByLfcIsPrintedByCandump) {
  // GIVEN candump listening on vcan0 (known to be listening: it printed a sync frame)
  lfc::can::Socket sock("vcan0");
  Capture dump("harness_candump", "candump -L vcan0");
  ASSERT_TRUE(dump.wait_listening(sock, "vcan0 7FF#")) << "candump did not start: " << dump.err();
  // WHEN lfc sends an extended frame
  lfc::can::Frame f;
  f.id = 0x1001550A;
  f.len = 8;
  const std::uint8_t payload[8] = {0x78, 0x56, 0x34, 0x12, 0x00, 0xCD, 0xAB, 0xC0};
  std::copy(std::begin(payload), std::end(payload), f.data);
  ASSERT_EQ(sock.send(f), lfc::can::IoStatus::ok);
  // THEN candump printed that ID (8 hex digits: extended) and data
  EXPECT_TRUE(dump.wait_for("vcan0 1001550A#7856341200CDABC0", 1)) << "candump printed: " << dump.out();
}

TEST(VcanHarness, FrameFromCansendIsReceivedByLfc) {
  lfc::can::Socket sock("vcan0");
  ASSERT_EQ(std::system("cansend vcan0 0004060A#0003A03FF7C020C0"), 0);
  lfc::can::Frame f;
  ASSERT_EQ(sock.receive(f, 2000), lfc::can::IoStatus::ok);
  EXPECT_TRUE(f.extended);
  EXPECT_EQ(f.id, 0x0004060Au);
  ASSERT_EQ(f.len, 8);
  const std::uint8_t expected[8] = {0x00, 0x03, 0xA0, 0x3F, 0xF7, 0xC0, 0x20, 0xC0};
  for (int i = 0; i < 8; ++i) EXPECT_EQ(f.data[i], expected[i]) << "byte " << i;
}

TEST(VcanHarness, StandardFrameFromCansendKeepsItsFlags) {
  lfc::can::Socket sock("vcan0");
  ASSERT_EQ(std::system("cansend vcan0 123#DEADBEEF"), 0);
  lfc::can::Frame f;
  ASSERT_EQ(sock.receive(f, 2000), lfc::can::IoStatus::ok);
  EXPECT_FALSE(f.extended);
  EXPECT_EQ(f.id, 0x123u);
  EXPECT_EQ(f.len, 4);
  EXPECT_EQ(f.data[0], 0xDE);
  EXPECT_EQ(f.data[3], 0xEF);
}

TEST(VcanHarness, MissingInterfaceIsNamedInTheError) {
  try {
    lfc::can::Socket sock("nosuchcan7");
    FAIL() << "opening a missing interface did not throw";
  } catch (const lfc::can::CanError& e) {
    EXPECT_NE(std::string(e.what()).find("nosuchcan7"), std::string::npos) << e.what();
  }
}

}  // namespace
