// lfc::can::MemoryBus (label unit, no kernel CAN needed): ordered delivery with receive
// stamps, overflow dropped and counted without blocking the sender, timeouts, a blocked
// receiver woken by a send, two DroneCanNodes talking over it, and no allocation per frame.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "alloc_counter.hpp"
#include "lfc/can/dronecan/messages.hpp"
#include "lfc/can/memory_bus.hpp"
#include "lfc/can/node.hpp"
#include "lfc/common/clock.hpp"

namespace {

using lfc::can::Frame;
using lfc::can::IoStatus;
using lfc::can::MemoryBus;

Frame numbered(std::uint32_t i) {
  Frame f;
  f.id = 0x1000 + i;
  f.len = 4;
  f.data[0] = static_cast<std::uint8_t>(i & 0xFF);
  f.data[1] = static_cast<std::uint8_t>((i >> 8) & 0xFF);
  return f;
}

TEST(MemoryBus, DeliversEveryFrameInOrderWithAReceiveStamp) {
  // GIVEN a bus; WHEN a sends 300 frames THEN b receives them all, in order, stamped between
  // the first send and the end (CLOCK_REALTIME), and a receives nothing of its own.
  auto bus = std::make_unique<MemoryBus>();
  const std::int64_t before = lfc::realtime_now_ns();
  for (std::uint32_t i = 0; i < 300; ++i) ASSERT_EQ(bus->a().send(numbered(i)), IoStatus::ok);
  const std::int64_t after = lfc::realtime_now_ns();
  std::int64_t last_stamp = 0;
  for (std::uint32_t i = 0; i < 300; ++i) {
    Frame f;
    ASSERT_EQ(bus->b().receive(f, 0), IoStatus::ok) << "frame " << i;
    EXPECT_EQ(f.id, 0x1000 + i);
    EXPECT_EQ(f.len, 4);
    EXPECT_EQ(f.data[0], i & 0xFF);
    EXPECT_EQ(f.data[1], (i >> 8) & 0xFF);
    EXPECT_GE(f.stamp_ns, before);
    EXPECT_LE(f.stamp_ns, after);
    EXPECT_GE(f.stamp_ns, last_stamp);
    last_stamp = f.stamp_ns;
  }
  Frame f;
  EXPECT_EQ(bus->b().receive(f, 0), IoStatus::timeout);
  EXPECT_EQ(bus->a().receive(f, 0), IoStatus::timeout);
  EXPECT_EQ(bus->a().sent(), 300U);
  EXPECT_EQ(bus->b().received(), 300U);
  EXPECT_EQ(bus->b().dropped(), 0U);
}

TEST(MemoryBus, BothDirectionsAreIndependent) {
  auto bus = std::make_unique<MemoryBus>();
  ASSERT_EQ(bus->a().send(numbered(1)), IoStatus::ok);
  ASSERT_EQ(bus->b().send(numbered(2)), IoStatus::ok);
  Frame f;
  ASSERT_EQ(bus->a().receive(f, 0), IoStatus::ok);
  EXPECT_EQ(f.id, 0x1002U);
  ASSERT_EQ(bus->b().receive(f, 0), IoStatus::ok);
  EXPECT_EQ(f.id, 0x1001U);
}

TEST(MemoryBus, AFullReceiveQueueDropsAndCountsWithoutBlockingTheSender) {
  // GIVEN a receiver that does not read; WHEN 40 frames more than its queue holds are sent
  // THEN every send returns ok at once, the 40 newest are dropped and counted at the receiver,
  // and the oldest kQueueFrames arrive in order.
  auto bus = std::make_unique<MemoryBus>();
  const std::uint32_t total = static_cast<std::uint32_t>(MemoryBus::kQueueFrames) + 40;
  const auto t0 = std::chrono::steady_clock::now();
  for (std::uint32_t i = 0; i < total; ++i) ASSERT_EQ(bus->a().send(numbered(i)), IoStatus::ok);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(1));
  EXPECT_EQ(bus->b().dropped(), 40U);
  EXPECT_EQ(bus->a().sent(), total);
  for (std::uint32_t i = 0; i < MemoryBus::kQueueFrames; ++i) {
    Frame f;
    ASSERT_EQ(bus->b().receive(f, 0), IoStatus::ok);
    EXPECT_EQ(f.id, 0x1000 + i);
  }
  Frame f;
  EXPECT_EQ(bus->b().receive(f, 0), IoStatus::timeout);
  // Room again: delivery resumes.
  ASSERT_EQ(bus->a().send(numbered(7)), IoStatus::ok);
  ASSERT_EQ(bus->b().receive(f, 0), IoStatus::ok);
  EXPECT_EQ(f.id, 0x1007U);
}

TEST(MemoryBus, ReceiveWaitsAtMostItsTimeout) {
  auto bus = std::make_unique<MemoryBus>();
  Frame f;
  const std::int64_t t0 = lfc::mono_now_ns();
  EXPECT_EQ(bus->b().receive(f, 30), IoStatus::timeout);
  const std::int64_t waited = lfc::mono_now_ns() - t0;
  EXPECT_GE(waited, 29'000'000);
  EXPECT_LT(waited, 2'000'000'000);
}

TEST(MemoryBus, ASendWakesABlockedReceiver) {
  // GIVEN b blocked in receive(5 s) on another thread; WHEN a sends THEN it returns the frame
  // long before the timeout.
  auto bus = std::make_unique<MemoryBus>();
  std::atomic<int> status{-1};
  Frame got;
  std::int64_t returned_ns = 0;
  std::thread rx([&] {
    status.store(static_cast<int>(bus->b().receive(got, 5000)));
    returned_ns = lfc::mono_now_ns();
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  const std::int64_t sent_ns = lfc::mono_now_ns();
  ASSERT_EQ(bus->a().send(numbered(9)), IoStatus::ok);
  rx.join();
  EXPECT_EQ(status.load(), static_cast<int>(IoStatus::ok));
  EXPECT_EQ(got.id, 0x1009U);
  EXPECT_LT(returned_ns - sent_ns, 1'000'000'000);
}

TEST(MemoryBus, TheLinkIsAlwaysUp) {
  auto bus = std::make_unique<MemoryBus>();
  EXPECT_EQ(bus->a().check_link(), lfc::can::LinkEvent::none);
  EXPECT_EQ(bus->a().link_state(), lfc::can::LinkState::up);
}

TEST(MemoryBus, TwoDroneCanNodesTalkOverIt) {
  // GIVEN lfcd's node (100) on a() and a flight controller node (10) on b(); WHEN each sends
  // NodeStatus and lfcd sends the explicit stop THEN each sees the other online and the FC
  // side completes the stop transfer.
  auto bus = std::make_unique<MemoryBus>();
  lfc::can::DroneCanNodeConfig ca;
  ca.node_id = 100;
  lfc::can::DroneCanNodeConfig cb;
  cb.node_id = 10;
  lfc::can::DroneCanNode lfcd(bus->a(), ca);
  lfc::can::DroneCanNode fc(bus->b(), cb);
  const std::int64_t now = lfc::mono_now_ns();
  ASSERT_EQ(lfcd.send_node_status(now), IoStatus::ok);
  ASSERT_EQ(fc.send_node_status(now), IoStatus::ok);
  ASSERT_EQ(lfcd.send_stop(lfc::can::OutputMode::attitude, 4), IoStatus::ok);
  const std::uint32_t lfcd_sent = lfcd.stats().tx_transfers;
  fc.poll(now + 1'000'000, 100, 64);
  lfcd.poll(now + 1'000'000, 100, 64);
  EXPECT_TRUE(fc.nodes().entry(100).seen);
  EXPECT_TRUE(lfcd.nodes().entry(10).seen);
  EXPECT_EQ(lfcd_sent, 2U);
  EXPECT_EQ(fc.stats().rx_transfers, lfcd_sent);  // NodeStatus + the two-frame stop
  EXPECT_EQ(fc.stats().rx_decode_errors, 0U);
  EXPECT_EQ(lfcd.stats().rx_own_node_id, 0U);
}

TEST(MemoryBus, SendAndReceiveAllocateNothing) {
  auto bus = std::make_unique<MemoryBus>();
  Frame f;
  (void)bus->a().send(numbered(0));
  (void)bus->b().receive(f, 0);
  const long before = lfc::can::test::allocation_count();
  for (std::uint32_t i = 0; i < 1000; ++i) {
    (void)bus->a().send(numbered(i));
    (void)bus->b().receive(f, 0);
  }
  (void)bus->b().receive(f, 1);
  EXPECT_EQ(lfc::can::test::allocation_count(), before);
}

}  // namespace
