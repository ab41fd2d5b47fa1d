// ReferenceStage: the reference generator's work, driven by hand on the shipped configuration.
#include "threads/reference_generator/reference_stage.hpp"

#include "lfc/lfcd/daemon_config.hpp"
#include "source_dir.hpp"
#include "stage_inputs.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace lfc::lfcd {
namespace {

constexpr std::int64_t kMs = 1'000'000;

class ReferenceStageTest : public ::testing::Test {
 protected:
  ReferenceStageTest() : cfg(DaemonConfig::load(std::string(LFC_SOURCE_DIR) + "/config/lfcd.yaml")), stage(cfg) {}

  /// A healthy bus report and a fresh mocap sample at `pos` (perfect tracking when pos is the
  /// last reference), then one step 10 ms later with `commands`.
  ReferenceOutputs step(std::span<const command::CommandRequest> commands = {}, double mocap_age_ms = 2.0) {
    now += 10 * kMs;
    mocap.seq++;
    mocap.pos_W_m = pos;
    ReferenceInputs in = test::healthy_inputs(mocap, now, static_cast<std::int64_t>(mocap_age_ms * 1e6));
    in.obstacles = obstacles.count > 0 ? &obstacles : nullptr;
    in.commands = commands;
    return stage.step(in, now);
  }

  static command::CommandRequest command(command::CommandKind kind, std::uint32_t id) {
    command::CommandRequest r;
    r.kind = kind;
    r.raw_kind = static_cast<std::uint8_t>(kind);
    r.request_id = id;
    return r;
  }

  ReferenceOutputs send(command::CommandKind kind, std::uint32_t id) {
    const command::CommandRequest r = command(kind, id);
    return step(std::span<const command::CommandRequest>(&r, 1));
  }

  /// Arm (id 1), take off (id 2) and climb with perfect tracking until HOLD.
  void climb_to_hold() {
    ASSERT_TRUE(send(command::CommandKind::Arm, 1).answers[0].accepted);
    ASSERT_TRUE(send(command::CommandKind::Takeoff, 2).answers[0].accepted);
    for (int i = 0; i < 1000; ++i) {
      const ReferenceOutputs o = step();
      pos = o.reference.pos_W_m;
      if (o.reference.state == flight::State::kHold) return;
    }
    FAIL() << "no HOLD after 10 s of take-off";
  }

  DaemonConfig cfg;
  ReferenceStage stage;
  MocapState mocap{};
  ObstacleSet obstacles{};
  Arr3 pos{0.0, 0.0, 0.0};
  std::int64_t now = 1000 * kMs;
};

TEST_F(ReferenceStageTest, CommandsAreAnsweredInOrderWithTheirIdsAndEveryTransitionIsHandedOn) {
  const command::CommandRequest both[2] = {command(command::CommandKind::Arm, 7), command(command::CommandKind::Takeoff, 8)};
  const ReferenceOutputs o = step(both);
  ASSERT_EQ(o.answers.size(), 2u);
  EXPECT_EQ(o.answers[0].request_id, 7u);
  EXPECT_TRUE(o.answers[0].accepted) << o.answers[0].reason;
  EXPECT_EQ(o.answers[1].request_id, 8u);
  EXPECT_TRUE(o.answers[1].accepted) << o.answers[1].reason;
  EXPECT_EQ(o.reference.state, flight::State::kTakeoff);
  ASSERT_EQ(o.transitions.size(), 2u) << "both of this step's transitions, not only the last";
  EXPECT_EQ(o.transitions[0].to, flight::State::kArmed);
  EXPECT_EQ(o.transitions[1].from, flight::State::kArmed);
  EXPECT_EQ(o.transitions[1].to, flight::State::kTakeoff);
  const ReferenceOutputs quiet = step();
  EXPECT_TRUE(quiet.answers.empty());
  EXPECT_TRUE(quiet.transitions.empty()) << "no new transition, nothing handed on";
}

TEST_F(ReferenceStageTest, UnknownCommandKindIsRejectedByNameKeepingItsNumber) {
  command::CommandRequest r = command(command::CommandKind::Unknown, 3);
  r.raw_kind = 42;
  const ReferenceOutputs o = step(std::span<const command::CommandRequest>(&r, 1));
  ASSERT_EQ(o.answers.size(), 1u);
  EXPECT_FALSE(o.answers[0].accepted);
  EXPECT_EQ(o.answers[0].raw_kind, 42u);
  EXPECT_STREQ(o.answers[0].reason, flight::to_string(flight::Reason::kRejectUnknownCommand));
  EXPECT_EQ(o.reference.state, flight::State::kDisarmed);
}

TEST_F(ReferenceStageTest, ArmingWithoutMocapOrBusIsRefusedAndTheReferenceRestsOnTheVehicle) {
  const command::CommandRequest arm = command(command::CommandKind::Arm, 1);
  ReferenceInputs in;
  in.commands = std::span<const command::CommandRequest>(&arm, 1);
  const ReferenceOutputs o = stage.step(in, now);
  ASSERT_EQ(o.answers.size(), 1u);
  EXPECT_FALSE(o.answers[0].accepted);
  EXPECT_STRNE(o.answers[0].reason, "");
  EXPECT_EQ(o.reference.action, flight::Action::kMotorsOff);
  EXPECT_FALSE(o.reference.mocap_fresh);
}

TEST_F(ReferenceStageTest, TakeoffClimbsAtTheTakeoffSpeedToTheTakeoffHeightThenHolds) {
  ASSERT_TRUE(send(command::CommandKind::Arm, 1).answers[0].accepted);
  ASSERT_TRUE(send(command::CommandKind::Takeoff, 2).answers[0].accepted);
  const double per_step = cfg.reference.takeoff_speed_mps * 0.01;
  double z = step().reference.pos_W_m[2];
  for (int i = 0; i < 20; ++i) {
    const ReferenceOutputs o = step();
    EXPECT_NEAR(o.reference.pos_W_m[2] - z, per_step, 1e-9);
    EXPECT_DOUBLE_EQ(o.reference.vel_W_mps[2], cfg.reference.takeoff_speed_mps);
    EXPECT_EQ(o.reference.action, flight::Action::kTrack);
    z = o.reference.pos_W_m[2];
  }
  flight::State s = flight::State::kTakeoff;
  double top = 0.0;
  for (int i = 0; i < 1000 && s != flight::State::kHold; ++i) {
    const ReferenceOutputs o = step();
    pos = o.reference.pos_W_m;  // perfect tracking
    s = o.reference.state;
    top = o.reference.pos_W_m[2];
  }
  EXPECT_EQ(s, flight::State::kHold);
  EXPECT_NEAR(top, cfg.flight.takeoff_height_m, cfg.flight.takeoff_tolerance_m);
}

TEST_F(ReferenceStageTest, LandDescendsAtTheLandSpeed) {
  ASSERT_NO_FATAL_FAILURE(climb_to_hold());
  ASSERT_TRUE(send(command::CommandKind::Land, 3).answers[0].accepted);
  double z = step().reference.pos_W_m[2];
  for (int i = 0; i < 20; ++i) {
    const ReferenceOutputs o = step();
    EXPECT_EQ(o.reference.state, flight::State::kLand);
    EXPECT_NEAR(z - o.reference.pos_W_m[2], cfg.flight.land_speed_mps * 0.01, 1e-9);
    EXPECT_DOUBLE_EQ(o.reference.vel_W_mps[2], -cfg.flight.land_speed_mps);
    z = o.reference.pos_W_m[2];
  }
}

TEST_F(ReferenceStageTest, MissionFollowsTheLeaderAndAnObstacleNearTheVehicleActsThroughTheField) {
  ASSERT_NO_FATAL_FAILURE(climb_to_hold());
  ASSERT_TRUE(send(command::CommandKind::StartTrajectory, 3).answers[0].accepted);
  // No obstacle: V_ob is zero, the ideal is the mission's leader, metrics are handed on.
  std::uint64_t samples = 0;
  for (int i = 0; i < 50; ++i) {
    const ReferenceOutputs o = step();
    pos = o.reference.pos_W_m;
    EXPECT_EQ(o.reference.state, flight::State::kMission);
    EXPECT_EQ(o.reference.obstacles_in_zone, 0u);
    EXPECT_DOUBLE_EQ(o.reference.obstacle_vel_W_mps[0], 0.0);
    ASSERT_NE(o.metrics, nullptr);
    EXPECT_GT(o.metrics->samples, samples);
    samples = o.metrics->samples;
  }
  // An obstacle 0.3 m to +x of the vehicle, zone 1 m: the field pushes toward -x.
  obstacles.count = 1;
  obstacles.items[0].pos_W_m = {pos[0] + 0.3, pos[1], pos[2]};
  obstacles.items[0].shape = ObstacleShape::Sphere;
  obstacles.items[0].radius_m = 0.1;
  obstacles.items[0].detection_radius_m = 1.0;
  const ReferenceOutputs o = step();
  EXPECT_EQ(o.reference.obstacles_in_zone, 1u);
  EXPECT_LT(o.reference.obstacle_vel_W_mps[0], 0.0);
  ASSERT_NE(o.metrics, nullptr);
  EXPECT_LT(o.metrics->min_clearance_m, 0.3);
  // A bad obstacle (zone smaller than the body) is dropped, not flown into the field.
  obstacles.items[0].detection_radius_m = 0.05;
  const ReferenceOutputs bad = step();
  EXPECT_EQ(bad.reference.obstacles_in_zone, 0u);
  EXPECT_DOUBLE_EQ(bad.reference.obstacle_vel_W_mps[0], 0.0);
}

TEST_F(ReferenceStageTest, AnObstacleFasterThanTheReferenceIsReportedOncePerEncounterAndCounted) {
  ASSERT_NO_FATAL_FAILURE(climb_to_hold());
  ASSERT_TRUE(send(command::CommandKind::StartTrajectory, 3).answers[0].accepted);
  for (int i = 0; i < 20; ++i) pos = step().reference.pos_W_m;
  // A sphere rushing at the vehicle along -x at 8 m/s (max_ref_speed_mps is 3): no rate of the
  // reference keeps its keep-out once it is close.
  obstacles.count = 1;
  obstacles.items[0].shape = ObstacleShape::Sphere;
  obstacles.items[0].radius_m = 0.1;
  obstacles.items[0].detection_radius_m = 0.6;
  obstacles.items[0].vel_W_mps = {-8.0, 0.0, 0.0};
  std::uint32_t most = 0, events = 0;
  MissionMetrics metrics;
  for (int i = 0; i < 30; ++i) {
    const double x = pos[0] + 1.2 - 0.08 * i;  // 8 m/s at 100 Hz
    obstacles.items[0].pos_W_m = {x, pos[1], pos[2]};
    const ReferenceOutputs o = step();
    pos = o.reference.pos_W_m;
    most = std::max(most, o.reference.obstacles_overrun);
    events = o.reference.overrun_events;
    ASSERT_NE(o.metrics, nullptr);
    metrics = *o.metrics;
  }
  EXPECT_EQ(most, 1u);
  EXPECT_EQ(events, 1u) << "one encounter, one event";
  EXPECT_GT(metrics.overrun_steps, 0u);
  EXPECT_GE(metrics.barrier_steps, metrics.overrun_steps);
  // Gone: nothing overrun any more, the event count stays.
  obstacles.count = 0;
  const ReferenceOutputs after = step();
  EXPECT_EQ(after.reference.obstacles_overrun, 0u);
  EXPECT_EQ(after.reference.overrun_events, 1u);
}

TEST_F(ReferenceStageTest, MocapOlderThanTheStaleLimitIsNotFresh) {
  EXPECT_TRUE(step({}, 5.0).reference.mocap_fresh);
  EXPECT_FALSE(step({}, cfg.flight.mocap_stale_ms + 10.0).reference.mocap_fresh);
}

TEST_F(ReferenceStageTest, JudgeTakesAgesAtTheReadersClockAndNeverNegative) {
  MocapState m;
  m.seq = 1;
  m.receive_ns = now + 1 * kMs;  // written between the cycle's wake-up and its read
  ReferenceInputs in;
  in.mocap = &m;
  in.bus.stamp_ns = now - 1 * kMs;
  in.bus.attitude_online = true;
  in.bus.ahrs_stamp_ns = now - 300 * kMs;
  const flight::Inputs f = stage.judge(in, now);
  EXPECT_EQ(f.mocap_age_ns, 0);
  EXPECT_EQ(f.ahrs_age_ns, 300 * kMs);
  EXPECT_FALSE(f.attitude_online) << "300 ms is past can.ahrs_timeout_ms";
  SupervisorState sup;
  sup.deadline_misses = 9;
  sup.loop_misses = {2, 0, 7};
  in.supervisor = &sup;
  const flight::Inputs judged = stage.judge(in, now);
  EXPECT_EQ(judged.loop_misses[0], 2u) << "each loop's count handed on, not the sum";
  EXPECT_EQ(judged.loop_misses[2], 7u);
}

}  // namespace
}  // namespace lfc::lfcd
