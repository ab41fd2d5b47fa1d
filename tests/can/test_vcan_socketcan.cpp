// The SocketCAN driver on vcan (label vcan): kernel filters, receive timestamps, error frames
// into a bus state, an interface that goes down / is deleted and re-created while in use.
// vcan1 is used for the link tests so vcan0 stays available to the others.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <string>
#include <thread>

#include "lfc/can/socketcan.hpp"
#include "lfc/common/clock.hpp"
#include "vcan_util.hpp"

namespace {

using lfc::can::BusState;
using lfc::can::Frame;
using lfc::can::IoStatus;
using lfc::can::LinkEvent;
using lfc::can::LinkState;
using lfc::can::Socket;
using lfc::can::SocketOptions;

Frame frame(std::uint32_t id, std::uint8_t len = 1) {
  Frame f;
  f.id = id;
  f.len = len;
  f.data[len - 1] = 0xC0;
  return f;
}

/// Receives until a data frame arrives or `timeout_ms` passes.
IoStatus receive_data(Socket& s, Frame& f, int timeout_ms) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
  while (std::chrono::steady_clock::now() < end) {
    const IoStatus st = s.receive(f, 100);
    if (st == IoStatus::ok || st == IoStatus::error || st == IoStatus::link_down) return st;
  }
  return IoStatus::timeout;
}

/// Calls check_link() every 50 ms until it reports `want` or 3 s pass; returns the events seen.
bool wait_for_link(Socket& s, LinkState want, LinkEvent* event = nullptr) {
  for (int i = 0; i < 60; ++i) {
    const LinkEvent e = s.check_link();
    if (e != LinkEvent::none && event != nullptr) *event = e;
    if (s.link_state() == want) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return false;
}

TEST(SocketCan, KernelFilterPassesOnlyTheChosenType) {
  SocketOptions o;
  o.filters.push_back({341U << 8, 0x00FFFF80U});  // NodeStatus message frames
  Socket rx("vcan0", o);
  Socket tx("vcan0");
  ASSERT_EQ(tx.send(frame(0x0004060A)), IoStatus::ok);  // RawCommand: filtered out
  ASSERT_EQ(tx.send(frame(0x1001550A)), IoStatus::ok);  // NodeStatus: passes
  Frame f;
  ASSERT_EQ(receive_data(rx, f, 2000), IoStatus::ok);
  EXPECT_EQ(f.id, 0x1001550Au);
  EXPECT_EQ(rx.receive(f, 200), IoStatus::timeout);
}

TEST(SocketCan, TooManyFiltersIsAStartUpError) {
  SocketOptions o;
  o.filters.resize(SocketOptions::kMaxFilters + 1);
  EXPECT_THROW(Socket("vcan0", o), lfc::can::CanError);
}

TEST(SocketCan, ReceivedFramesCarryAKernelTimestamp) {
  Socket rx("vcan0");
  Socket tx("vcan0");
  const std::int64_t before = lfc::realtime_now_ns();
  ASSERT_EQ(tx.send(frame(0x1001550A)), IoStatus::ok);
  Frame f;
  ASSERT_EQ(receive_data(rx, f, 2000), IoStatus::ok);
  const std::int64_t after = lfc::realtime_now_ns();
  EXPECT_GE(f.stamp_ns, before - 1'000'000);  // microsecond resolution
  EXPECT_LE(f.stamp_ns, after);
}

TEST(SocketCan, OwnFramesAreNotReceivedUnlessAsked) {
  Socket s("vcan0");
  SocketOptions own;
  own.receive_own = true;
  Socket echo("vcan0", own);
  ASSERT_EQ(s.send(frame(0x1001550A)), IoStatus::ok);
  ASSERT_EQ(echo.send(frame(0x1001550B)), IoStatus::ok);
  Frame f;
  ASSERT_EQ(receive_data(s, f, 2000), IoStatus::ok);
  EXPECT_EQ(f.id, 0x1001550Bu);  // the other socket's frame, not its own
  EXPECT_EQ(s.receive(f, 200), IoStatus::timeout);
  ASSERT_EQ(receive_data(echo, f, 2000), IoStatus::ok);
  EXPECT_EQ(f.id, 0x1001550Au);
  ASSERT_EQ(receive_data(echo, f, 2000), IoStatus::ok);
  EXPECT_EQ(f.id, 0x1001550Bu);  // its own echo
}

TEST(SocketCan, ErrorFramesDriveTheBusState) {
  Socket s("vcan0");
  ASSERT_EQ(s.bus_state(), BusState::error_active);
  Frame f;
  // cansend: an 8-digit ID with CAN_ERR_FLAG (0x20000000) is an error frame.
  ASSERT_EQ(std::system("cansend vcan0 20000004#0008000000000000"), 0);  // CRTL, TX warning
  ASSERT_EQ(s.receive(f, 2000), IoStatus::bus_event);
  EXPECT_EQ(s.bus_state(), BusState::error_warning);
  ASSERT_EQ(std::system("cansend vcan0 20000004#0020000000000000"), 0);  // CRTL, TX passive
  ASSERT_EQ(s.receive(f, 2000), IoStatus::bus_event);
  EXPECT_EQ(s.bus_state(), BusState::error_passive);
  ASSERT_EQ(std::system("cansend vcan0 20000040#0000000000000000"), 0);  // bus off
  ASSERT_EQ(s.receive(f, 2000), IoStatus::bus_event);
  EXPECT_EQ(s.bus_state(), BusState::bus_off);
  ASSERT_EQ(std::system("cansend vcan0 20000100#0000000000000000"), 0);  // restarted
  ASSERT_EQ(s.receive(f, 2000), IoStatus::bus_event);
  EXPECT_EQ(s.bus_state(), BusState::error_active);
  EXPECT_EQ(s.bus_restarts(), 1u);
  EXPECT_EQ(s.error_frames(), 4u);
}

TEST(SocketCan, InterfaceDownIsReportedAndRecovers) {
  Socket s("vcan1");
  ASSERT_EQ(s.send(frame(0x0004060A)), IoStatus::ok);
  ASSERT_EQ(std::system("ip link set vcan1 down"), 0);
  EXPECT_EQ(s.send(frame(0x0004060A)), IoStatus::link_down);
  EXPECT_EQ(s.last_errno(), ENETDOWN);
  LinkEvent e = LinkEvent::none;
  EXPECT_TRUE(wait_for_link(s, LinkState::down, &e));
  ASSERT_EQ(std::system("ip link set vcan1 up"), 0);
  EXPECT_TRUE(wait_for_link(s, LinkState::up, &e));
  EXPECT_EQ(e, LinkEvent::came_up);
  EXPECT_EQ(s.send(frame(0x0004060A)), IoStatus::ok);
}

TEST(SocketCan, InterfaceDeletedAndRecreatedIsReopened) {
  Socket s("vcan1");
  ASSERT_EQ(s.send(frame(0x0004060A)), IoStatus::ok);
  ASSERT_EQ(std::system("ip link delete vcan1"), 0);
  // The receive side notices first (ENODEV), then sending fails too.
  Frame f;
  const IoStatus r = s.receive(f, 1000);
  EXPECT_EQ(r, IoStatus::link_down) << lfc::can::to_string(r);
  EXPECT_EQ(s.send(frame(0x0004060A)), IoStatus::link_down);
  LinkEvent e = LinkEvent::none;
  EXPECT_TRUE(wait_for_link(s, LinkState::gone, &e));
  EXPECT_EQ(s.check_link(), LinkEvent::none);  // reported once
  ASSERT_EQ(std::system("ip link add dev vcan1 type vcan && ip link set vcan1 up"), 0);
  e = LinkEvent::none;
  EXPECT_TRUE(wait_for_link(s, LinkState::up, &e));
  EXPECT_EQ(e, LinkEvent::reopened);
  EXPECT_EQ(s.reopens(), 1u);
  // Frames flow both ways on the new interface.
  Socket peer("vcan1");
  ASSERT_EQ(s.send(frame(0x0004060A)), IoStatus::ok);
  ASSERT_EQ(receive_data(peer, f, 2000), IoStatus::ok);
  EXPECT_EQ(f.id, 0x0004060Au);
  ASSERT_EQ(peer.send(frame(0x1001550A)), IoStatus::ok);
  ASSERT_EQ(receive_data(s, f, 2000), IoStatus::ok);
  EXPECT_EQ(f.id, 0x1001550Au);
}

TEST(SocketCan, FullTransmitQueueIsReportedNotWaitedOn) {
  // GIVEN vcan1's transmit queue held by a "plug" qdisc that takes 4 frames (16 bytes each);
  // the QEMU guest of scripts/vcan-run loads sch_plug at boot; natively modprobe is tried.
  const std::string add = "tc qdisc add dev vcan1 root plug limit 64 2>/dev/null";
  if (std::system(add.c_str()) != 0) {
    (void)std::system("modprobe sch_plug 2>/dev/null");
    ASSERT_EQ(std::system(add.c_str()), 0) << "cannot add a plug qdisc to vcan1 (needs root and sch_plug)";
  }
  Socket s("vcan1");
  // WHEN more frames are sent than the queue holds
  int ok = 0;
  IoStatus st = IoStatus::ok;
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < 50 && st == IoStatus::ok; ++i) {
    st = s.send(frame(0x0004060A));
    ok += st == IoStatus::ok ? 1 : 0;
  }
  const auto took = std::chrono::steady_clock::now() - t0;
  const int err = s.last_errno();
  (void)std::system("tc qdisc del dev vcan1 root");
  // THEN send() said so at once (ENOBUFS), after the queue had filled, without blocking
  EXPECT_EQ(st, IoStatus::would_block) << lfc::can::to_string(st);
  EXPECT_EQ(err, ENOBUFS);
  EXPECT_GE(ok, 1);
  EXPECT_LE(ok, 8);
  EXPECT_LT(took, std::chrono::milliseconds(500));
  EXPECT_EQ(s.send(frame(0x0004060A)), IoStatus::ok);  // queue released: sends go out again
}

TEST(SocketCan, MissingInterfaceErrorNamesItAndTheFix) {
  try {
    Socket s("lfcmissing0");
    FAIL() << "opened a missing interface";
  } catch (const lfc::can::CanError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("lfcmissing0"), std::string::npos) << what;
    EXPECT_NE(what.find("not found"), std::string::npos) << what;
  }
}

}  // namespace
