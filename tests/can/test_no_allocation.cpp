// The RT paths of the codec allocate nothing: encode, framing, reassembly, decode and the
// trackers run with a global operator new that counts calls (label unit).
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "alloc_counter.hpp"
#include "lfc/can/dronecan/messages.hpp"
#include "lfc/can/dronecan/trackers.hpp"
#include "lfc/can/dronecan/transfer.hpp"


namespace {

namespace dc = lfc::dronecan;

TEST(NoAllocation, EncodeFrameReassembleDecodeAndTrack) {
  auto* rx = new dc::Reassembler(dc::kKnownTypes);  // construction may allocate; the loop must not
  dc::NodeTracker nodes;
  dc::EscStatusTracker escs;
  const long before = lfc::can::test::allocation_count();
  std::int64_t now = 0;
  for (int i = 0; i < 2000; ++i) {
    std::array<lfc::can::Frame, dc::kMaxTransferFrames> frames{};
    dc::RawCommand rc;
    rc.cmd_count = static_cast<std::uint8_t>(i % 21);
    const std::size_t n = dc::encode_frames(rc, 0, 10, static_cast<std::uint8_t>(i % 32), frames);
    for (std::size_t k = 0; k < n; ++k) {
      if (rx->accept(frames[k], now) == dc::RxStatus::complete) {
        dc::RawCommand back;
        ASSERT_TRUE(dc::decode(rx->transfer().payload, back));
      }
    }
    dc::EscStatus es;
    es.esc_index = static_cast<std::uint8_t>(i % 8);
    const std::size_t m = dc::encode_frames(es, 24, 20, static_cast<std::uint8_t>(i % 32), frames);
    for (std::size_t k = 0; k < m; ++k) {
      if (rx->accept(frames[k], now) == dc::RxStatus::complete) {
        dc::EscStatus back;
        ASSERT_TRUE(dc::decode(rx->transfer().payload, back));
        escs.update(rx->transfer().src, back, now);
      }
    }
    dc::NodeStatus ns;
    const std::size_t s = dc::encode_frames(ns, 24, 30, static_cast<std::uint8_t>(i % 32), frames);
    if (s == 1 && rx->accept(frames[0], now) == dc::RxStatus::complete) {
      dc::NodeStatus back;
      ASSERT_TRUE(dc::decode(rx->transfer().payload, back));
      nodes.update(30, back, now);
    }
    now += 2'500'000;
  }
  EXPECT_EQ(lfc::can::test::allocation_count() - before, 0);
  EXPECT_TRUE(nodes.online(30, now));
  EXPECT_TRUE(escs.all_online(8, now));
  delete rx;
}

}  // namespace
