// DroneCAN over vcan (label vcan): frames from can-utils decoded by the project, frames from
// the project decoded identically by `candump -L` + `lfc-can decode`, NodeStatus at 1 Hz,
// commands keeping their rate under a cangen flood, and the node riding through an interface
// deleted and re-created while it runs. Rates and tolerances suit the emulated CPUs of the
// QEMU test guest (scripts/vcan-run).
#include <gtest/gtest.h>
#include <pthread.h>
#include <sched.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <new>
#include <string>
#include <thread>
#include <vector>

#include "lfc/can/dronecan/candump.hpp"
#include "alloc_counter.hpp"
#include "lfc/can/dronecan/messages.hpp"
#include "lfc/can/node.hpp"
#include "lfc/common/clock.hpp"
#include "vcan_util.hpp"

namespace dc = lfc::dronecan;
using lfc::can::DroneCanNode;
using lfc::can::DroneCanNodeConfig;
using lfc::can::Frame;
using lfc::can::IoStatus;
using lfc::can::OutputMode;
using lfc::can::Socket;
using lfc::can::SocketOptions;
using lfc::can::test::Capture;
using lfc::can::test::count;
using lfc::can::test::lines;
using lfc::can::test::run;


namespace {

constexpr std::int64_t kMs = 1'000'000;

/// The cansend commands for one message transfer.
template <typename Msg>
std::string cansend_all(const char* iface, const Msg& m, std::uint8_t prio, std::uint8_t src, std::uint8_t tid) {
  std::array<Frame, dc::kMaxTransferFrames> frames{};
  const std::size_t n = dc::encode_frames(m, prio, src, tid, frames);
  std::string cmd;
  for (std::size_t i = 0; i < n; ++i) {
    std::array<char, 32> text{};
    dc::format_frame(frames[i], text);
    cmd += std::string(cmd.empty() ? "" : " && ") + "cansend " + iface + " " + text.data();
  }
  return cmd;
}

/// Polls the node until `done()` or `timeout_ms`.
template <typename Pred>
bool poll_until(DroneCanNode& node, Pred done, int timeout_ms) {
  const std::int64_t end = lfc::mono_now_ns() + timeout_ms * kMs;
  while (lfc::mono_now_ns() < end) {
    node.poll(lfc::mono_now_ns(), 20);
    if (done()) return true;
  }
  return false;
}

DroneCanNodeConfig config(std::uint8_t id) {
  DroneCanNodeConfig c;
  c.node_id = id;
  return c;
}

TEST(VcanDroneCan, FramesFromCansendAreDecodedByTheNode) {
  SocketOptions o;
  o.filters = lfc::can::dronecan_node_filters();
  Socket sock("vcan0", o);
  DroneCanNode node(sock, config(100));
  // GIVEN the reference NodeStatus from node 10, an ESC Status (3 frames) and an AHRS solution
  ASSERT_EQ(std::system("cansend vcan0 1001550A#7856341200CDABC0"), 0);
  dc::EscStatus es;
  es.esc_index = 2;
  es.rpm = -4321;
  es.voltage = 15.5F;
  ASSERT_EQ(std::system(cansend_all("vcan0", es, 24, 22, 5).c_str()), 0);
  dc::AhrsSolution ah;
  ah.timestamp_usec = 987654321;
  ah.orientation_xyzw = {0.0F, 0.0F, 0.5F, 0.875F};
  ah.angular_velocity = {0.125F, -0.25F, 1.5F};
  ASSERT_EQ(std::system(cansend_all("vcan0", ah, 16, 9, 0).c_str()), 0);
  // WHEN the node polls THEN the trackers and the AHRS hold them
  ASSERT_TRUE(poll_until(node, [&] { return node.ahrs_count() == 1 && node.escs().entry(2).seen; }, 3000))
      << "rx stats malformed " << node.rx_stats().malformed();
  const std::int64_t now = lfc::mono_now_ns();
  EXPECT_TRUE(node.nodes().online(10, now));
  EXPECT_EQ(node.nodes().entry(10).status.uptime_sec, 0x12345678u);
  EXPECT_EQ(node.nodes().entry(10).status.vendor_specific_status_code, 0xABCD);
  EXPECT_TRUE(node.escs().online(2, now));
  EXPECT_EQ(node.escs().entry(2).status.rpm, -4321);
  EXPECT_EQ(node.escs().entry(2).status.voltage, 15.5F);
  EXPECT_EQ(node.escs().entry(2).src, 22);
  EXPECT_EQ(node.ahrs().timestamp_usec, 987654321u);
  EXPECT_EQ(node.ahrs().orientation_xyzw[3], 0.875F);
  EXPECT_EQ(node.ahrs().angular_velocity[2], 1.5F);
  EXPECT_EQ(node.ahrs_src(), 9);
  // Stamped with the kernel's receive time on the monotonic clock: in the past, not long ago.
  EXPECT_LE(node.ahrs_stamp_ns(), now);
  EXPECT_GT(node.ahrs_stamp_ns(), now - 3'000 * kMs);
  EXPECT_EQ(node.stats().rx_decode_errors, 0u);
  EXPECT_EQ(node.rx_stats().malformed(), 0u);
  EXPECT_EQ(node.stats().rx_own_node_id, 0u);
  // A NodeStatus from another node using our ID (100 = 0x64) is flagged as a conflict.
  ASSERT_EQ(std::system("cansend vcan0 10015564#00000000000000C0"), 0);
  EXPECT_TRUE(poll_until(node, [&] { return node.stats().rx_own_node_id == 1; }, 3000));
}

TEST(VcanDroneCan, FramesFromTheNodeAreDecodedIdenticallyFromCandump) {
  Socket sock("vcan0");
  DroneCanNode node(sock, config(42));
  // GIVEN candump -L capturing vcan0
  Capture dump("dronecan_candump", "candump -L vcan0");
  ASSERT_TRUE(dump.wait_listening(sock, "vcan0 7FF#")) << "candump did not start: " << dump.err();
  // WHEN the node sends a RawCommand of 4, one of 8, an attitude setpoint and its NodeStatus
  const std::array<std::int16_t, 4> four{0, 1000, 8191, -8192};
  ASSERT_EQ(node.send_raw_command(four), IoStatus::ok);
  const std::array<std::int16_t, 8> eight{100, 200, 300, 400, 500, 600, 700, 800};
  ASSERT_EQ(node.send_raw_command(eight), IoStatus::ok);
  dc::AttitudeSetpoint sp;
  sp.armed = true;
  sp.roll = 0.25F;
  sp.pitch = -0.125F;
  sp.yaw = 1.5F;
  sp.thrust = 0.5F;
  ASSERT_EQ(node.send_attitude_setpoint(sp), IoStatus::ok);
  ASSERT_EQ(node.send_node_status(lfc::mono_now_ns()), IoStatus::ok);
  // 1 + 3 frames of RawCommand (ID 0004062A), 2 of the setpoint (004E202A), 1 NodeStatus (1801552A)
  ASSERT_TRUE(dump.wait_for("vcan0 1801552A#", 1)) << dump.out();
  dump.stop();
  EXPECT_EQ(count(dump.out(), "vcan0 0004062A#"), 4u);
  EXPECT_EQ(count(dump.out(), "vcan0 004E202A#"), 2u);
  // THEN lfc-can decodes from the candump log exactly what was sent (the sync frames are notes)
  const auto got = lines(run(std::string(LFC_CAN_TOOL) + " decode " + dump.out_path() + " 2>/dev/null"));
  const std::vector<std::string> want{
      R"({"type":"uavcan.equipment.esc.RawCommand","src":42,"prio":0,"tid":0,"cmd":[0,1000,8191,-8192]})",
      R"({"type":"uavcan.equipment.esc.RawCommand","src":42,"prio":0,"tid":1,"cmd":[100,200,300,400,500,600,700,800]})",
      R"({"type":"lfc.AttitudeSetpoint","src":42,"prio":0,"tid":0,"armed":true,"yaw_mode":0,"roll":0.25,"pitch":-0.125,"yaw":1.5,"thrust":0.5})",
      R"({"type":"uavcan.protocol.NodeStatus","src":42,"prio":24,"tid":0,"uptime_sec":0,"health":0,"mode":0,"sub_mode":0,"vendor_specific_status_code":0})",
  };
  EXPECT_EQ(got, want) << "candump log:\n" << dump.out();
  // The single-frame RawCommand is the reference vector with this node's ID.
  EXPECT_NE(dump.out().find("vcan0 0004062A#0003A03FF7C020C0"), std::string::npos);
}

TEST(VcanDroneCan, LiveDumpPrintsTransfersAsTheyArrive) {
  Socket sock("vcan0");
  DroneCanNode node(sock, config(43));
  Capture dump("dronecan_lfc_can_dump", std::string(LFC_CAN_TOOL) + " dump vcan0 -n 2");
  ASSERT_TRUE(dump.wait_listening(sock, "7FF# dropped")) << "lfc-can dump did not start: " << dump.err();
  ASSERT_EQ(node.send_stop(OutputMode::motors, 4), IoStatus::ok);
  ASSERT_EQ(node.send_stop(OutputMode::attitude, 0), IoStatus::ok);
  ASSERT_TRUE(dump.wait_for("\n", 2)) << dump.out() << dump.err();
  const std::vector<std::string> want{
      R"({"type":"uavcan.equipment.esc.RawCommand","src":43,"prio":0,"tid":0,"cmd":[0,0,0,0]})",
      R"({"type":"lfc.AttitudeSetpoint","src":43,"prio":0,"tid":0,"armed":false,"yaw_mode":0,"roll":0,"pitch":0,"yaw":0,"thrust":0})",
  };
  EXPECT_EQ(lines(dump.out()), want);
}

TEST(VcanDroneCan, NodeStatusIsSentAtOneHertzWithItsUptime) {
  SocketOptions o;
  o.filters.push_back({341U << 8, 0x00FFFF80U});
  Socket listener("vcan0", o);
  Socket sock("vcan0");
  DroneCanNode node(sock, config(44));
  std::vector<std::int64_t> stamps;
  std::vector<std::uint32_t> uptimes;
  dc::Reassembler rx(dc::kKnownTypes);
  const std::int64_t end = lfc::mono_now_ns() + 3'500 * kMs;
  while (lfc::mono_now_ns() < end) {
    node.poll(lfc::mono_now_ns(), 0);
    Frame f;
    if (listener.receive(f, 20) == IoStatus::ok && rx.accept(f, lfc::mono_now_ns()) == dc::RxStatus::complete) {
      dc::NodeStatus ns;
      ASSERT_TRUE(dc::decode(rx.transfer().payload, ns));
      EXPECT_EQ(rx.transfer().src, 44);
      stamps.push_back(f.stamp_ns);
      uptimes.push_back(ns.uptime_sec);
    }
  }
  ASSERT_EQ(stamps.size(), 4u);  // at 0, 1, 2, 3 s
  EXPECT_EQ(uptimes, (std::vector<std::uint32_t>{0, 1, 2, 3}));
  for (std::size_t i = 1; i < stamps.size(); ++i) {
    const double period_ms = static_cast<double>(stamps[i] - stamps[i - 1]) / 1e6;
    EXPECT_NEAR(period_ms, 1000.0, 150.0);
  }
}

TEST(VcanDroneCan, CommandsKeepTheirRateWhileCangenFloodsTheBus) {
  // A listener that sees only RawCommand frames (kernel filter), stamping them.
  SocketOptions only_raw;
  only_raw.filters.push_back({1030U << 8, 0x00FFFF80U});
  Socket listener("vcan0", only_raw);
  SocketOptions all;
  Socket flood_counter("vcan0", all);
  SocketOptions node_opts;
  node_opts.filters = lfc::can::dronecan_node_filters();
  Socket sock("vcan0", node_opts);
  DroneCanNode node(sock, config(45));

  std::atomic<bool> stop{false};
  std::vector<std::int64_t> arrivals;
  std::size_t flood_frames = 0;
  std::thread listen([&] {
    Frame f;
    while (!stop) {
      if (listener.receive(f, 50) == IoStatus::ok) arrivals.push_back(f.stamp_ns);
    }
  });
  std::thread count_flood([&] {
    Frame f;
    while (!stop) {
      if (flood_counter.receive(f, 50) == IoStatus::ok) ++flood_frames;
    }
  });
  // GIVEN cangen flooding random extended frames (gap FLOOD_GAP_MS, default 0: as fast as it can)
  const char* gap_env = std::getenv("LFC_TEST_FLOOD_GAP_MS");
  const std::string gap = gap_env != nullptr ? gap_env : "0";
  std::thread flood([&] { run("timeout 5 cangen vcan0 -e -g " + gap + " -i -n 2000000 2>/dev/null"); });
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  // WHEN the node sends a RawCommand every 10 ms (100 Hz) for 3 s, from a SCHED_FIFO thread as
  // the daemon's CAN thread is (where permitted: root in the guest). The gap bounds allow for
  // an emulated guest's vCPU being descheduled by a busy host (stalls of ~100 ms were seen).
  sched_param prio{};
  prio.sched_priority = 50;
  const bool fifo = pthread_setschedparam(pthread_self(), SCHED_FIFO, &prio) == 0;
  const double max_gap_ms = fifo ? 250.0 : 400.0;
  constexpr int kCommands = 300;
  int sent_ok = 0;
  std::vector<std::int64_t> sent_at;
  const std::array<std::int16_t, 4> cmd{100, 100, 100, 100};
  auto next = std::chrono::steady_clock::now();
  for (int i = 0; i < kCommands; ++i) {
    next += std::chrono::milliseconds(10);
    if (node.send_raw_command(cmd) == IoStatus::ok) {
      ++sent_ok;
      sent_at.push_back(lfc::mono_now_ns());
    }
    node.poll(lfc::mono_now_ns(), 0, 16);
    std::this_thread::sleep_until(next);
  }
  prio.sched_priority = 0;
  (void)pthread_setschedparam(pthread_self(), SCHED_OTHER, &prio);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  stop = true;
  listen.join();
  count_flood.join();
  flood.join();
  auto worst_gap_ms = [](const std::vector<std::int64_t>& t) {
    std::int64_t g = 0;
    for (std::size_t i = 1; i < t.size(); ++i) g = std::max(g, t[i] - t[i - 1]);
    return static_cast<double>(g) / 1e6;
  };
  auto rate_hz = [](const std::vector<std::int64_t>& t) {
    return t.size() < 2 ? 0.0 : static_cast<double>(t.size() - 1) / (static_cast<double>(t.back() - t.front()) / 1e9);
  };
  std::printf("%s: flood frames seen %zu; commands sent %d at %.1f Hz (worst gap %.1f ms); received %zu at %.1f Hz "
              "(worst gap %.1f ms)\n",
              fifo ? "SCHED_FIFO" : "SCHED_OTHER", flood_frames, sent_ok, rate_hz(sent_at), worst_gap_ms(sent_at), arrivals.size(), rate_hz(arrivals),
              worst_gap_ms(arrivals));
  // THEN the commands left at their rate, and the bus delivered them
  ASSERT_GT(flood_frames, 1000u) << "cangen did not flood the bus";
  EXPECT_GE(sent_ok, kCommands * 95 / 100);
  EXPECT_NEAR(rate_hz(sent_at), 100.0, 10.0);
  EXPECT_LT(worst_gap_ms(sent_at), max_gap_ms);
  EXPECT_GE(arrivals.size(), static_cast<std::size_t>(kCommands * 90 / 100));
  EXPECT_LT(worst_gap_ms(arrivals), max_gap_ms);
  // The kernel filter kept the flood away from the node (a random frame may match by chance).
  EXPECT_LT(node.stats().rx_frames, flood_frames / 100 + 1);
}

TEST(VcanDroneCan, NodeRidesThroughTheInterfaceBeingDeletedAndRecreated) {
  Socket sock("vcan1");
  DroneCanNodeConfig c = config(46);
  c.link_check_period_ns = 100 * kMs;
  DroneCanNode node(sock, c);
  const std::array<std::int16_t, 4> cmd{0, 0, 0, 0};
  auto run_for = [&](int ms, int& ok, int& down) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(ms);
    while (std::chrono::steady_clock::now() < end) {
      const IoStatus s = node.send_raw_command(cmd);
      ok += s == IoStatus::ok ? 1 : 0;
      down += s == IoStatus::link_down ? 1 : 0;
      node.poll(lfc::mono_now_ns(), 20);
    }
  };
  int ok = 0, down = 0;
  run_for(300, ok, down);
  EXPECT_GT(ok, 0);
  EXPECT_EQ(down, 0);
  // WHEN vcan1 is deleted under the running node
  ASSERT_EQ(std::system("ip link delete vcan1"), 0);
  ok = down = 0;
  run_for(600, ok, down);
  // THEN sends report link_down and the link monitor says it disappeared
  EXPECT_GT(down, 0);
  EXPECT_EQ(sock.link_state(), lfc::can::LinkState::gone);
  EXPECT_EQ(node.stats().last_link_event, lfc::can::LinkEvent::disappeared);
  // WHEN it is re-created THEN the node reopens it and commands flow again
  ASSERT_EQ(std::system("ip link add dev vcan1 type vcan && ip link set vcan1 up"), 0);
  Socket peer("vcan1");
  ok = down = 0;
  run_for(800, ok, down);
  EXPECT_EQ(node.stats().last_link_event, lfc::can::LinkEvent::reopened);
  EXPECT_EQ(sock.link_state(), lfc::can::LinkState::up);
  EXPECT_GT(ok, 0);
  Frame f;
  int seen = 0;
  while (peer.receive(f, 0) == IoStatus::ok) seen += f.id == dc::message_can_id(0, 1030, 46) ? 1 : 0;
  EXPECT_GT(seen, 0) << "no RawCommand reached the re-created vcan1";
}

TEST(VcanDroneCan, SendAndReceivePathsDoNotAllocate) {
  Socket sock("vcan0");
  Socket peer("vcan0");
  DroneCanNodeConfig c = config(47);
  c.link_check_period_ns = 10 * kMs;  // exercise check_link() in the loop too
  DroneCanNode node(sock, c);
  std::array<Frame, dc::kMaxTransferFrames> esc_frames{};
  dc::EscStatus es;
  const std::size_t n_esc = dc::encode_frames(es, 24, 20, 0, esc_frames);
  const std::array<std::int16_t, 8> cmd{1, 2, 3, 4, 5, 6, 7, 8};
  dc::AttitudeSetpoint sp;
  const long before = lfc::can::test::allocation_count();
  for (int i = 0; i < 200; ++i) {
    for (std::size_t k = 0; k < n_esc; ++k) {
      esc_frames[k].data[esc_frames[k].len - 1] =
          static_cast<std::uint8_t>((esc_frames[k].data[esc_frames[k].len - 1] & 0xE0U) | static_cast<unsigned>(i % 32));
      (void)peer.send(esc_frames[k]);
    }
    (void)node.send_raw_command(cmd);
    (void)node.send_attitude_setpoint(sp);
    (void)node.send_stop(OutputMode::motors, 4);
    (void)node.poll(lfc::mono_now_ns(), 1);
  }
  const long allocations = lfc::can::test::allocation_count() - before;
  EXPECT_EQ(allocations, 0);
  EXPECT_GT(node.stats().tx_transfers, 500u);
  EXPECT_TRUE(node.escs().entry(0).seen);
}

TEST(VcanDroneCan, BadNodeConfigIsRejectedWithTheField) {
  Socket sock("vcan0");
  DroneCanNodeConfig c;
  c.node_id = 0;
  try {
    DroneCanNode node(sock, c);
    FAIL() << "node_id 0 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "DroneCanNodeConfig.node_id = 0 is outside [1, 127]");
  }
  c.node_id = 5;
  c.node_status_period_ns = 2'000'000'000;
  EXPECT_THROW(DroneCanNode(sock, c), std::invalid_argument);
}

}  // namespace
