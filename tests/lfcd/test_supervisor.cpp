// The supervisor's 10 Hz decision without threads or DDS: the monitors' faults and misses handed
// on, the watchdog withheld while a thread stalls and otherwise sent on its period, the
// allocation guard armed once after the settling second, the statistics on their period, link
// changes worded; and one tick() through real monitors (FakeClock) into the SupervisorState
// buffer. Also the run's statistics document (run_stats.hpp): key order and null for NaN.
#include "supervisor/run_stats.hpp"
#include "supervisor/supervisor.hpp"

#include "lfc/rt/clock.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace lfc::lfcd {
namespace {

constexpr std::int64_t kMs = 1'000'000;
constexpr auto kStalled = static_cast<std::uint32_t>(rt::Fault::kStalled);
constexpr auto kMiss = static_cast<std::uint32_t>(rt::Fault::kDeadlineMiss);
constexpr auto kStale = static_cast<std::uint32_t>(rt::Fault::kInputStale);

/// A supervisor whose wiring is never touched by step() (tick() is tested separately).
struct Fixture {
  rt::MonitorBoard board;
  rt::LatestValue<MocapState> mocap;
  rt::LatestValue<BusHealth> bus;
  rt::LatestValue<SupervisorState> out;
  SdNotifier notifier;
  Supervisor make(const SupervisorConfig& cfg, std::int64_t start_ns = 0) {
    return Supervisor(cfg, {board, mocap, bus, out, notifier, nullptr, nullptr, nullptr, nullptr}, start_ns);
  }
};

SupervisorConfig config() {
  SupervisorConfig c;
  c.watchdog_period_ns = 500 * kMs;
  c.stats_period_ns = 10'000 * kMs;
  c.mocap_lost_ns = 500 * kMs;
  c.ahrs_timeout_ms = 100.0;
  return c;
}

TEST(Supervisor, FoldsEveryThreadsFaultsAndHandsOnTheMisses) {
  Fixture f;
  Supervisor s = f.make(config());
  SupervisorInputs in;
  in.fault_word = rt::MonitorBoard::bit(1, rt::Fault::kDeadlineMiss) | rt::MonitorBoard::bit(3, rt::Fault::kInputStale);
  in.deadline_misses = 17;
  in.loop_misses = {4, 13};
  const SupervisorTick t = s.step(in, 100 * kMs);
  EXPECT_EQ(t.state.faults, kMiss | kStale);
  EXPECT_EQ(t.state.deadline_misses, 17u);
  EXPECT_EQ(t.state.loop_misses[0], 4u);
  EXPECT_EQ(t.state.loop_misses[1], 13u);
  EXPECT_FALSE(t.stalled);
  in.fault_word = rt::MonitorBoard::bit(7, rt::Fault::kStalled);
  EXPECT_EQ(s.step(in, 200 * kMs).state.faults, kStalled) << "the last thread's byte counts too";
}

TEST(Supervisor, WatchdogOnItsPeriodAndWithheldWhileAThreadStalls) {
  Fixture f;
  Supervisor s = f.make(config());
  SupervisorInputs ok;
  SupervisorInputs stalled;
  stalled.fault_word = rt::MonitorBoard::bit(2, rt::Fault::kStalled);
  EXPECT_TRUE(s.step(ok, 100 * kMs).send_watchdog) << "due at start";
  EXPECT_FALSE(s.step(ok, 200 * kMs).send_watchdog);
  EXPECT_FALSE(s.step(ok, 500 * kMs).send_watchdog);
  EXPECT_TRUE(s.step(ok, 600 * kMs).send_watchdog) << "a period after the last one";
  const SupervisorTick t = s.step(stalled, 1200 * kMs);
  EXPECT_TRUE(t.stalled);
  EXPECT_FALSE(t.send_watchdog) << "withheld: systemd must restart a stalled daemon";
  EXPECT_FALSE(s.step(stalled, 1300 * kMs).send_watchdog);
  EXPECT_TRUE(s.step(ok, 1400 * kMs).send_watchdog) << "sent again as soon as the stall is over";
}

TEST(Supervisor, NoWatchdogWhenSystemdAskedForNone) {
  Fixture f;
  SupervisorConfig c = config();
  c.watchdog_period_ns = 0;
  Supervisor s = f.make(c);
  for (std::int64_t t = 100; t <= 2000; t += 100) EXPECT_FALSE(s.step({}, t * kMs).send_watchdog) << t;
}

TEST(Supervisor, ArmsTheAllocationGuardOnceAfterTheSettlingSecond) {
  Fixture f;
  Supervisor s = f.make(config(), 5000 * kMs);
  EXPECT_FALSE(s.step({}, 5100 * kMs).arm_alloc_guard);
  EXPECT_FALSE(s.step({}, 6000 * kMs).arm_alloc_guard) << "one second is not more than one second";
  EXPECT_TRUE(s.step({}, 6100 * kMs).arm_alloc_guard);
  EXPECT_FALSE(s.step({}, 6200 * kMs).arm_alloc_guard) << "once";
  EXPECT_FALSE(s.step({}, 9000 * kMs).arm_alloc_guard);
}

TEST(Supervisor, StatisticsOnTheirPeriod) {
  Fixture f;
  Supervisor s = f.make(config());
  EXPECT_FALSE(s.step({}, 9900 * kMs).log_stats);
  EXPECT_TRUE(s.step({}, 10'000 * kMs).log_stats);
  EXPECT_FALSE(s.step({}, 10'100 * kMs).log_stats);
  EXPECT_FALSE(s.step({}, 19'900 * kMs).log_stats);
  EXPECT_TRUE(s.step({}, 20'050 * kMs).log_stats);
}

TEST(Supervisor, WordsLinkChangesOnceEach) {
  Fixture f;
  Supervisor s = f.make(config());
  SupervisorInputs in;
  EXPECT_TRUE(s.step(in, 100 * kMs).link_events.empty()) << "nothing received yet is not a loss";
  in.mocap.seq = 1;
  in.mocap.receive_ns = 195 * kMs;
  in.mocap.rate_hz = 100.0;
  SupervisorTick t = s.step(in, 200 * kMs);
  ASSERT_EQ(t.link_events.size(), 1u);
  EXPECT_FALSE(t.link_events[0].warning);
  EXPECT_EQ(t.link_events[0].text, "mocap receiving at 100 Hz");
  EXPECT_TRUE(s.step(in, 300 * kMs).link_events.empty()) << "no change, no event";
  t = s.step(in, 900 * kMs);
  ASSERT_EQ(t.link_events.size(), 1u);
  EXPECT_TRUE(t.link_events[0].warning);
  EXPECT_EQ(t.link_events[0].text, "mocap lost: no sample for 705 ms");
}

TEST(Supervisor, TickRunsTheStallChecksAndWritesTheStateForTheGenerator) {
  Fixture f;
  rt::FakeClock clock(0);
  rt::MonitorConfig a;
  a.name = "mocap";
  a.period_ns = 10 * kMs;
  a.deadline_ns = 5 * kMs;
  rt::MonitorConfig b = a;
  b.name = "pos";
  rt::ThreadMonitor ma(a, clock);
  rt::ThreadMonitor mb(b, clock);
  (void)f.board.add(ma);
  (void)f.board.add(mb);
  const auto cycle = [](std::int64_t planned_ns, std::int64_t end_ns) {
    rt::CycleSample c;
    c.planned_ns = planned_ns;
    c.woke_ns = planned_ns;
    c.end_ns = end_ns;
    return c;
  };
  // mocap: one cycle on time and one past its deadline; pos: nothing, so it stalls.
  ma.record(cycle(0, 1 * kMs));
  ma.record(cycle(10 * kMs, 18 * kMs));
  clock.set_ns(60 * kMs);  // pos: 60 ms without a cycle > 5 periods
  Supervisor s = f.make(config());
  s.tick(100 * kMs);
  SupervisorState st;
  ASSERT_NE(f.out.read(st), 0u) << "the tick wrote the generator's input";
  EXPECT_EQ(st.deadline_misses, 1u);
  EXPECT_EQ(st.faults, kStalled) << "pos stalled; one miss is no deadline fault yet";
  // pos runs again: the stall clears on its next cycle and the next tick says so.
  mb.record(cycle(60 * kMs, 61 * kMs));
  s.tick(200 * kMs);
  ASSERT_NE(f.out.read(st), 0u);
  EXPECT_EQ(st.faults, 0u);
}

TEST(RunStats, KeysInTheirOrderAndNullForNonFinite) {
  RunStats r;
  ThreadRunStats t;
  t.name = "pos\"1";
  t.deadline_misses = 2;
  r.threads = {t, t};
  r.mission.flown = false;
  r.mission.duration_s = std::numeric_limits<double>::quiet_NaN();
  r.mocap_to_can_latency.p50_ns = 1500;
  r.run_s = 12.5;
  const json::Json doc = to_json(r);
  std::vector<std::string> keys;
  for (const auto& [k, v] : doc.items()) keys.push_back(k);
  EXPECT_EQ(keys, (std::vector<std::string>{"threads", "deadline_misses", "mocap_to_can_latency_us", "mission",
                                            "final_state", "alloc_guard", "mocap", "can", "ahrs_late_events",
                                            "deadline_bursts", "commands_sent", "stop_commands_sent", "run_s",
                                            "obstacles", "published", "onboard_log"}));
  // (Values are compared as C++ values: GoogleTest would print a json as a container.)
  EXPECT_EQ(doc["deadline_misses"].get<std::uint64_t>(), 4u) << "the threads' sum";
  EXPECT_EQ(doc["threads"][0]["name"].get<std::string>(), "pos\"1");
  EXPECT_TRUE(doc["mission"]["duration_s"].is_null());
  EXPECT_EQ(doc["mission"]["min_clearance_m"].get<double>(), -1.0) << "no mission flown";
  EXPECT_EQ(doc["mocap_to_can_latency_us"]["p50"].get<double>(), 1.5);
  EXPECT_EQ(doc["final_state"].get<std::string>(), "DISARMED");
  EXPECT_EQ(doc["obstacles"]["source"].get<std::string>(), "both");
  EXPECT_TRUE(doc["obstacles"]["bodies"].is_array());
  EXPECT_TRUE(doc["obstacles"]["bodies"].empty());
  const std::string text = json::dump(doc, 2);
  EXPECT_NE(text.find("\"duration_s\": null"), std::string::npos) << text;
  EXPECT_EQ(text.find(": nan"), std::string::npos) << text;
  EXPECT_NE(text.find("\"name\": \"pos\\\"1\""), std::string::npos) << "strings escaped";
  EXPECT_TRUE(json::Json::parse(text) == doc) << text;
}

TEST(RunStats, ObstacleBodiesWithTheirCountersInConfigurationOrder) {
  RunStats r;
  r.obstacles.source = "bodies";
  r.obstacles.bodies.push_back({101, "rt/vrpn_mocap/pole/pose", {500, 490, 4, 6, 0, 0, 0}, 2, 1});
  r.obstacles.bodies.push_back({7, "rt/vrpn_mocap/box/pose", {}, 0, 0});
  const json::Json o = to_json(r)["obstacles"];
  std::vector<std::string> keys;
  for (const auto& [k, v] : o.items()) keys.push_back(k);
  EXPECT_EQ(keys, (std::vector<std::string>{"source", "arrays_accepted", "arrays_rejected", "bodies"}));
  ASSERT_EQ(o["bodies"].size(), 2u);
  const json::Json& b = o["bodies"][0];
  keys.clear();
  for (const auto& [k, v] : b.items()) keys.push_back(k);
  EXPECT_EQ(keys, (std::vector<std::string>{"id", "topic", "received", "accepted", "rejected_nan", "rejected_jump",
                                            "rejected_stale", "rejected_out_of_order", "rejected_future", "appeared",
                                            "dropped"}));
  EXPECT_EQ(b["id"].get<std::uint32_t>(), 101u);
  EXPECT_EQ(b["topic"].get<std::string>(), "rt/vrpn_mocap/pole/pose");
  EXPECT_EQ(b["accepted"].get<std::uint64_t>(), 490u);
  EXPECT_EQ(b["rejected_jump"].get<std::uint64_t>(), 6u);
  EXPECT_EQ(b["dropped"].get<std::uint64_t>(), 1u);
  EXPECT_EQ(o["bodies"][1]["id"].get<std::uint32_t>(), 7u);
}

}  // namespace
}  // namespace lfc::lfcd
