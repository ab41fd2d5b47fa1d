// A decentralized fleet vehicle (lfc/lfcd/fleet.hpp): its configuration and topic names, the
// neighbour table's checks, the stale rule, the common start, and the reference stage flying the
// fleet law on what the table hands it.
#include "../common/key_table.hpp"
#include "lfc/lfcd/daemon_config.hpp"
#include "lfc/lfcd/fleet.hpp"
#include "source_dir.hpp"
#include "stage_inputs.hpp"
#include "threads/reference_generator/reference_stage.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include <unistd.h>

namespace lfc::lfcd {
namespace {

constexpr std::int64_t kMs = 1'000'000;
const std::string kSource = LFC_SOURCE_DIR;

std::string shipped_config() {
  std::ifstream in(kSource + "/config/lfcd.yaml");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The shipped config/lfcd.yaml flying the fleet SIL's mission, with fleet.name `name` and the
/// other edits `edit` makes to the text, loaded from a file (errors name it).
DaemonConfig fleet_config(const std::string& name, const std::string& edit_from = "", const std::string& edit_to = "") {
  std::string text = shipped_config();
  text = std::regex_replace(text, std::regex("\nmission: experiment_arc\n"),
                            "\nmission: " + kSource + "/config/sim-scenarios/fleet_triangle_sil.yaml\n");
  text = std::regex_replace(text, std::regex("\n  name: \"\" "), "\n  name: \"" + name + "\" ");
  if (!edit_from.empty()) text = std::regex_replace(text, std::regex(edit_from), edit_to);
  const std::string path = (std::filesystem::temp_directory_path() / ("lfc_fleet_" + std::to_string(::getpid()) + ".yaml")).string();
  std::ofstream(path) << text;
  return DaemonConfig::load(path);
}

std::string load_error(const std::string& name, const std::string& from = "", const std::string& to = "") {
  try {
    (void)fleet_config(name, from, to);
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "(loaded without error)";
}

TEST(FleetConfig, EmptyNameIsTheSingleVehicleWithTodaysTopicNames) {
  const DaemonConfig c = DaemonConfig::load(kSource + "/config/lfcd.yaml");
  EXPECT_FALSE(c.fleet.enabled());
  EXPECT_EQ(c.dds.topics.odom, "rt/lfc/odom");
  EXPECT_EQ(c.dds.topics.command, "rt/lfc/command");
  EXPECT_EQ(c.dds.topics.command_ack, "rt/lfc/command_ack");
  EXPECT_EQ(c.dds.topics.mocap_pose, "rt/vrpn_mocap/lfc1/pose");
  EXPECT_EQ(vehicle_topic_prefix(""), "rt/lfc");
}

TEST(FleetConfig, NamePutsEveryTopicUnderItAndTakesTheRosterFromTheMission) {
  const DaemonConfig c = fleet_config("b");
  ASSERT_TRUE(c.fleet.enabled());
  EXPECT_EQ(c.dds.topics.odom, "rt/b/lfc/odom");
  EXPECT_EQ(c.dds.topics.command, "rt/b/lfc/command");
  EXPECT_EQ(c.dds.topics.command_ack, "rt/b/lfc/command_ack");
  EXPECT_EQ(c.dds.topics.obstacles, "rt/b/lfc/obstacles");
  EXPECT_EQ(c.dds.topics.health, "rt/b/lfc/health");
  EXPECT_EQ(c.dds.topics.mocap_pose, "rt/vrpn_mocap/lfc1/pose") << "the mocap topic is its own key";
  EXPECT_EQ(c.fleet.self, 1u);
  EXPECT_DOUBLE_EQ(c.fleet.offset_m[0], -0.3);
  EXPECT_DOUBLE_EQ(c.fleet.offset_m[1], 0.52);
  ASSERT_EQ(c.fleet.members.size(), 2u);
  EXPECT_EQ(c.fleet.members[0].name, "a");
  EXPECT_EQ(c.fleet.members[1].name, "c");
  EXPECT_DOUBLE_EQ(c.fleet.members[1].offset_m[1], -0.52);
  EXPECT_TRUE(c.fleet.members[0].neighbour) << "complete graph";
  EXPECT_GT(c.fleet.members[0].body_radius_m, 0.1);
  EXPECT_EQ(c.fleet.command_topic, "rt/fleet/command");
}

TEST(FleetConfig, UnknownNameIsRefusedNamingTheKeyAndTheRoster) {
  const std::string e = load_error("z");
  EXPECT_NE(e.find("fleet.name"), std::string::npos) << e;
  EXPECT_NE(e.find("'z' is not a vehicle of the mission's fleet"), std::string::npos) << e;
  EXPECT_NE(e.find("a, b, c"), std::string::npos) << e;
}

TEST(FleetConfig, NameWithoutAFleetMissionIsRefused) {
  const std::string e = load_error("a", "/config/sim-scenarios/fleet_triangle_sil.yaml", "/config/sim-scenarios/experiment_arc_sil.yaml");
  EXPECT_NE(e.find("fleet.name"), std::string::npos) << e;
  EXPECT_NE(e.find("needs a mission with a fleet: section"), std::string::npos) << e;
}

TEST(FleetConfig, NameThatIsNoTopicNamespaceIsRefused) {
  const std::string e = load_error("a/b");
  EXPECT_NE(e.find("is not a topic namespace"), std::string::npos) << e;
}

TEST(FleetConfig, AnotherTopicPrefixBesideANameIsRefused) {
  const std::string e = load_error("a", "\n  topic_prefix: rt/lfc\n", "\n  topic_prefix: rt/other\n");
  EXPECT_NE(e.find("dds.topic_prefix"), std::string::npos) << e;
  EXPECT_NE(e.find("is set by fleet.name"), std::string::npos) << e;
}

TEST(FleetConfig, EveryNumberKeyComesFromItsTableAndItsRangeIsEnforced) {
  const test::KeyValues want = {{"stale_ms", 250},        {"min_rate_hz", 8},        {"rate_window_s", 0.5},
                                {"max_future_ms", 20},    {"stale_growth_mps", 0.3}, {"stale_max_growth_m", 0.7},
                                {"max_start_delay_s", 30}};
  const scenario::Scenario no_fleet;
  const auto doc = [](const std::string& text) { return config::Section::load_string(text, "lfcd.yaml"); };
  test::expect_members(fleet_config_from_section(doc(test::yaml_lines(want)), no_fleet), FleetConfig::number_keys(), want);
  test::expect_loading_refuses_each_key(FleetConfig::number_keys(), [&](const std::string& k, const std::string& v) {
    (void)fleet_config_from_section(doc(k + ": " + v), no_fleet);
  });
}

TEST(FleetConfig, OutOfRangeStaleThresholdIsRefusedWithItsKey) {
  const std::string e = load_error("a", "\n  stale_ms: 300 ", "\n  stale_ms: 1 ");
  EXPECT_NE(e.find("fleet.stale_ms"), std::string::npos) << e;
}

class NeighbourTableTest : public ::testing::Test {
 protected:
  NeighbourTableTest() : cfg(fleet_config("a").fleet), table(cfg) {}
  FleetConfig cfg;
  NeighbourTable table;
};

TEST_F(NeighbourTableTest, NanSampleIsRejectedCountedAndLeavesTheLastGoodOne) {
  const std::int64_t t = 5000 * kMs;
  ASSERT_EQ(table.offer(0, t, {1, 2, 1.2}, {0.1, 0, 0}, t + kMs), NeighbourVerdict::accepted);
  const double nan = std::nan("");
  EXPECT_EQ(table.offer(0, t + 100 * kMs, {nan, 2, 1.2}, {0, 0, 0}, t + 101 * kMs), NeighbourVerdict::nonfinite);
  EXPECT_EQ(table.offer(0, t + 200 * kMs, {1, 2, 1.2}, {0, INFINITY, 0}, t + 201 * kMs), NeighbourVerdict::nonfinite);
  EXPECT_EQ(table.counters(0).nonfinite, 2u);
  EXPECT_EQ(table.counters(0).received, 3u);
  EXPECT_EQ(table.counters(0).accepted, 1u);
  EXPECT_DOUBLE_EQ(table.view().items[0].pos_W_m[0], 1.0);
  EXPECT_EQ(table.view().items[0].seq, 1u);
}

TEST_F(NeighbourTableTest, FutureAndOutOfOrderSamplesAndUnknownMembersAreRejected) {
  const std::int64_t t = 5000 * kMs;
  EXPECT_EQ(table.offer(1, t + 60 * kMs, {0, 0, 1}, {0, 0, 0}, t), NeighbourVerdict::future) << "60 ms ahead > 50 ms";
  EXPECT_EQ(table.offer(1, t + 40 * kMs, {0, 0, 1}, {0, 0, 0}, t), NeighbourVerdict::accepted) << "40 ms ahead is clock noise";
  EXPECT_EQ(table.offer(1, t + 30 * kMs, {0, 0, 1}, {0, 0, 0}, t + 10 * kMs), NeighbourVerdict::out_of_order);
  EXPECT_EQ(table.offer(7, t, {0, 0, 1}, {0, 0, 0}, t), NeighbourVerdict::unknown_member);
  EXPECT_EQ(table.counters(1).future, 1u);
  EXPECT_EQ(table.counters(1).out_of_order, 1u);
}

TEST_F(NeighbourTableTest, NeverHeardMembersAreReportedUntilTheirFirstSample) {
  EXPECT_EQ(table.never_heard(), 0b11u);
  const std::int64_t t = 5000 * kMs;
  (void)table.offer(1, t, {0, 0, 1}, {0, 0, 0}, t);
  EXPECT_EQ(table.never_heard(), 0b01u);
  std::array<guidance::FleetMember, kMaxNeighbours> out{};
  const FleetJudgement j = judge_fleet(cfg, table.view(), t, out);
  EXPECT_EQ(j.never_heard, 1u);
  EXPECT_EQ(j.members, 1u) << "a member never heard has no position: not placed";
}

TEST_F(NeighbourTableTest, AViewWithoutTheRostersMembersCountsThemNeverHeard) {
  // The reference generator before the first FleetView arrives: an empty view.
  std::array<guidance::FleetMember, kMaxNeighbours> out{};
  const FleetJudgement j = judge_fleet(cfg, FleetView{}, 5000 * kMs, out);
  EXPECT_EQ(j.never_heard, cfg.members.size());
  EXPECT_EQ(j.members, 0u);
}

/// Member 0 heard at 10 Hz for 1 s, the last sample at t_last at (1, 0, 1.2) moving 0.2 m/s in x.
void feed_10hz(NeighbourTable& table, std::int64_t t_last) {
  for (int i = 10; i >= 0; --i) {
    const std::int64_t t = t_last - i * 100 * kMs;
    const double x = 1.0 - 0.02 * i;
    ASSERT_EQ(table.offer(0, t, {x, 0, 1.2}, {0.2, 0, 0}, t + 2 * kMs), NeighbourVerdict::accepted);
  }
}

TEST_F(NeighbourTableTest, FreshNeighbourIsAConsensusNeighbourWhereItsVelocityHasTakenIt) {
  const std::int64_t t = 5000 * kMs;
  feed_10hz(table, t);
  std::array<guidance::FleetMember, kMaxNeighbours> out{};
  const FleetJudgement j = judge_fleet(cfg, table.view(), t + 100 * kMs, out);
  EXPECT_EQ(j.fresh, 1u);
  EXPECT_EQ(j.stale, 0u);
  EXPECT_TRUE(out[0].neighbour);
  EXPECT_NEAR(out[0].pos_W_m.x(), 1.0 + 0.2 * 0.1, 1e-9) << "extrapolated over its 100 ms age";
  EXPECT_DOUBLE_EQ(out[0].body_radius_m, cfg.members[0].body_radius_m);
  EXPECT_DOUBLE_EQ(out[0].offset_m.y(), 0.52);
}

TEST_F(NeighbourTableTest, OldNeighbourIsKeptAtItsLastPositionWithAGrowingRadiusAndLeavesTheConsensus) {
  const std::int64_t t = 5000 * kMs;
  feed_10hz(table, t);
  std::array<guidance::FleetMember, kMaxNeighbours> out{};
  const FleetJudgement j = judge_fleet(cfg, table.view(), t + 1000 * kMs, out);  // 1 s unseen > 300 ms
  EXPECT_EQ(j.stale, 1u);
  EXPECT_EQ(j.stale_mask, 0b1u);
  ASSERT_EQ(j.members, 1u) << "never silently dropped";
  EXPECT_FALSE(out[0].neighbour);
  EXPECT_DOUBLE_EQ(out[0].pos_W_m.x(), 1.0) << "its last position";
  EXPECT_DOUBLE_EQ(out[0].vel_W_mps.x(), 0.2) << "and its last velocity";
  EXPECT_NEAR(out[0].body_radius_m, cfg.members[0].body_radius_m + 0.5 * 1.0, 1e-9);
  // Growth is capped (stale_max_growth_m 1.0).
  (void)judge_fleet(cfg, table.view(), t + 60'000 * kMs, out);
  EXPECT_NEAR(out[0].body_radius_m, cfg.members[0].body_radius_m + 1.0, 1e-9);
}

TEST_F(NeighbourTableTest, SlowNeighbourIsStaleThoughItsLastSampleIsYoung) {
  const std::int64_t t = 5000 * kMs;
  // Two samples 900 ms apart: 1 arrival interval in the 1 s window, rate about 1 Hz < 5 Hz.
  ASSERT_EQ(table.offer(0, t - 900 * kMs, {1, 0, 1.2}, {0, 0, 0}, t - 900 * kMs), NeighbourVerdict::accepted);
  ASSERT_EQ(table.offer(0, t, {1, 0, 1.2}, {0, 0, 0}, t), NeighbourVerdict::accepted);
  std::array<guidance::FleetMember, kMaxNeighbours> out{};
  const FleetJudgement j = judge_fleet(cfg, table.view(), t + 10 * kMs, out);
  EXPECT_LT(table.view().items[0].rate_hz, cfg.min_rate_hz);
  EXPECT_EQ(j.stale, 1u);
  EXPECT_FALSE(out[0].neighbour);
}

TEST(FleetStart, StartTimeMustBeGivenNotPastTheWindowAndNotTooFarAhead) {
  const std::int64_t now = 1'700'000'000'000'000'000LL;
  std::string why;
  EXPECT_FALSE(check_fleet_start(0, now, 5000, 60, why));
  EXPECT_NE(why.find("needs start_time"), std::string::npos) << why;
  EXPECT_FALSE(check_fleet_start(now - 6'000 * kMs, now, 5000, 60, why));
  EXPECT_NE(why.find("in the past"), std::string::npos) << why;
  EXPECT_FALSE(check_fleet_start(now + 61'000 * kMs, now, 5000, 60, why));
  EXPECT_NE(why.find("max_start_delay_s"), std::string::npos) << why;
  EXPECT_TRUE(check_fleet_start(now + 3'000 * kMs, now, 5000, 60, why));
  EXPECT_TRUE(check_fleet_start(now - 1'000 * kMs, now, 5000, 60, why)) << "a late receiver joins the running leader";
}

/// One fleet vehicle's reference stage, hovering at its slot, with a hand-fed FleetView.
class FleetStageTest : public ::testing::Test {
 protected:
  explicit FleetStageTest(const std::string& name = "a") : cfg(fleet_config(name)), stage(cfg), table(cfg.fleet) {
    const Eigen::Vector3d slot = cfg.mission.sample(0.0).pos_W_m + eig(cfg.fleet.offset_m);
    pos = arr(Eigen::Vector3d(slot.x(), slot.y(), 0.0));
  }

  ReferenceOutputs step(std::span<const command::CommandRequest> commands = {}, bool fresh_mocap = true) {
    now += 10 * kMs;
    if (fresh_mocap) {
      mocap.seq++;
      mocap_at = now - 2 * kMs;
    }
    mocap.pos_W_m = pos;
    ReferenceInputs in = test::healthy_inputs(mocap, now, now - mocap_at);
    in.commands = commands;
    in.fleet = &table.view();
    const ReferenceOutputs o = stage.step(in, now);
    pos = o.reference.pos_W_m;  // perfect tracking
    return o;
  }
  ReferenceOutputs send(command::CommandKind kind, std::uint32_t id, std::int64_t start_mono_ns = 0) {
    command::CommandRequest r;
    r.kind = kind;
    r.raw_kind = static_cast<std::uint8_t>(kind);
    r.request_id = id;
    r.fleet = start_mono_ns != 0;
    r.start_mono_ns = start_mono_ns;
    return step(std::span<const command::CommandRequest>(&r, 1));
  }
  void climb_to_hold() {
    ASSERT_TRUE(send(command::CommandKind::Arm, 1).answers[0].accepted);
    ASSERT_TRUE(send(command::CommandKind::Takeoff, 2).answers[0].accepted);
    for (int i = 0; i < 1000; ++i) {
      if (step().reference.state == flight::State::kHold) return;
    }
    FAIL() << "no HOLD after 10 s of take-off";
  }

  DaemonConfig cfg;
  ReferenceStage stage;
  NeighbourTable table;
  MocapState mocap{};
  std::int64_t mocap_at = 0;  // the last fresh sample's arrival
  Arr3 pos{};
  std::int64_t now = 1000 * kMs;
};

TEST_F(FleetStageTest, CommonStartTimeMakesTheLeaderTheSameFunctionOfTimeWhenEverTheCommandArrived) {
  climb_to_hold();
  const std::int64_t start = now + 500 * kMs;  // the fleet's common t = 0, half a second ahead
  const ReferenceOutputs first = send(command::CommandKind::StartTrajectory, 3, start);
  ASSERT_TRUE(first.answers[0].accepted) << first.answers[0].reason;
  const Eigen::Vector3d d = eig(cfg.fleet.offset_m);
  // Before the start the leader waits at L(0): the ideal reference is this vehicle's slot L(0) + d.
  EXPECT_LT((eig(first.reference.ideal_pos_W_m) - (cfg.mission.sample(0.0).pos_W_m + d)).norm(), 1e-12);
  ReferenceOutputs o = first;
  for (int i = 0; i < 300; ++i) o = step();  // 3 s: 2.5 s after the start
  const double t_s = static_cast<double>(now - start) * 1e-9;
  ASSERT_GT(t_s, 2.0);  // 3 s after the command, 2.51 s after the start
  EXPECT_LT((eig(o.reference.ideal_pos_W_m) - (cfg.mission.sample(t_s).pos_W_m + d)).norm(), 1e-12)
      << "the leader is L(now - start), not L(now - the command's arrival)";
}

TEST_F(FleetStageTest, AFailsafeDuringTheMissionKeepsTheFleetsCommonTimeLine) {
  climb_to_hold();
  const std::int64_t start = now;
  ASSERT_TRUE(send(command::CommandKind::StartTrajectory, 3, start).answers[0].accepted);
  for (int i = 0; i < 200; ++i) (void)step();
  // Mocap silent for 150 ms (stale: the failsafe), then back: MISSION is entered again.
  ReferenceOutputs during = step();
  for (int i = 0; i < 15; ++i) during = step({}, false);
  ASSERT_NE(during.reference.action, flight::Action::kTrack) << "the failsafe held the reference";
  ReferenceOutputs o = step();
  for (int i = 0; i < 100; ++i) o = step();
  ASSERT_EQ(o.reference.action, flight::Action::kTrack);
  ASSERT_EQ(o.reference.target, flight::Target::kMission);
  const double t_s = static_cast<double>(now - start) * 1e-9;
  EXPECT_LT((eig(o.reference.ideal_pos_W_m) - (cfg.mission.sample(t_s).pos_W_m + eig(cfg.fleet.offset_m))).norm(), 1e-12)
      << "the leader goes on from the common start, not from the re-entry";
}

TEST_F(FleetStageTest, StaleNeighbourOnTheSlotIsStillAvoidedWithItsGrownRadius) {
  cfg.fleet.stale_growth_mps = 0.1;  // the stage reads its configuration by reference
  cfg.fleet.stale_max_growth_m = 0.3;
  climb_to_hold();
  // Neighbour 0 was last seen 0.35 m beside this vehicle, 1 s before the mission starts.
  const Eigen::Vector3d here = eig(pos);
  const Eigen::Vector3d there = here + Eigen::Vector3d(0.0, 0.35, 0.0);
  (void)table.offer(0, now - 1000 * kMs, arr(there), {0, 0, 0}, now - 1000 * kMs);
  (void)table.offer(1, now, {50, 50, 1.2}, {0, 0, 0}, now);  // far away
  ASSERT_TRUE(send(command::CommandKind::StartTrajectory, 3, now).answers[0].accepted);
  for (int i = 0; i < 400; ++i) (void)step();
  // 5 s unseen: grown by min(0.1 * 5, 0.3) = 0.3 m.
  const double grown = cfg.fleet.members[0].body_radius_m + 0.3;
  const double keep = cfg.vehicle.body_radius_m + cfg.gains.lfc.margin_m + cfg.gains.lfc.vehicle_margin_m;
  EXPECT_GT((eig(pos) - there).norm(), grown + keep - 0.02)
      << "the reference keeps out of the stale neighbour's grown sphere";
  ReferenceOutputs o = step();
  ASSERT_NE(o.metrics, nullptr);
  EXPECT_GT(o.metrics->stale_neighbour_steps, 100u);
  EXPECT_LT(o.metrics->min_neighbour_distance_m, 0.36);
}

}  // namespace
}  // namespace lfc::lfcd
