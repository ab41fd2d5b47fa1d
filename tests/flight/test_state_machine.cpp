// Tests of lfc::flight::StateMachine: every transition, every rejection with its reason, every
// failsafe at its threshold (just below: nothing; just above: the failsafe).
#include "lfc/flight/state_machine.hpp"

#include <gtest/gtest.h>

#include "../common/key_table.hpp"

#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>

namespace lfc::flight {
namespace {

constexpr std::int64_t kMs = 1'000'000;

class FlightTest : public ::testing::Test {
 protected:
  explicit FlightTest(Config c = Config{}) : cfg(c), sm(c) {}

  /// Healthy inputs at the current time: fresh mocap at 100 Hz, nodes online.
  Inputs good() const {
    Inputs in;
    in.now_ns = now_ns;
    in.mocap_received = true;
    in.mocap_age_ns = 5 * kMs;
    in.mocap_rate_hz = 100.0;
    in.pos_W_m = pos;
    in.vel_W_mps = vel;
    in.attitude_online = true;
    in.ahrs_age_ns = 5 * kMs;
    in.fc_node_online = true;
    in.escs_online = true;
    in.escs_healthy = true;
    in.mission_loaded = true;
    return in;
  }

  /// Advances time by dt and steps with `in` stamped at the new time.
  const Output& run(Inputs in, std::int64_t dt_ns = 10 * kMs) {
    now_ns += dt_ns;
    in.now_ns = now_ns;
    return sm.step(in);
  }

  CommandResult cmd(Command c) { return sm.command(c, good()); }

  void to_armed() { ASSERT_TRUE(cmd(Command::kArm).accepted); }
  void to_takeoff() {
    to_armed();
    ASSERT_TRUE(cmd(Command::kTakeoff).accepted);
  }
  void to_hold() {
    to_takeoff();
    pos.z() = 1.2;
    run(good());
    ASSERT_EQ(sm.output().state, State::kHold);
  }
  void to_mission() {
    to_hold();
    ASSERT_TRUE(cmd(Command::kMission).accepted);
  }
  void to_land() {
    to_hold();
    ASSERT_TRUE(cmd(Command::kLand).accepted);
  }
  void to_killed() { ASSERT_TRUE(cmd(Command::kKill).accepted); }
  void to_state(State s) {
    switch (s) {
      case State::kDisarmed: break;
      case State::kArmed: to_armed(); break;
      case State::kTakeoff: to_takeoff(); break;
      case State::kHold: to_hold(); break;
      case State::kMission: to_mission(); break;
      case State::kLand: to_land(); break;
      case State::kKilled: to_killed(); break;
    }
    ASSERT_EQ(sm.output().state, s);
  }

  void expect_reject(Command c, Inputs in, Reason why) {
    const State before = sm.output().state;
    const auto r = sm.command(c, in);
    EXPECT_FALSE(r.accepted) << to_string(c);
    EXPECT_EQ(r.reason, why) << to_string(c) << ": got '" << to_string(r.reason) << "'";
    EXPECT_TRUE(is_rejection(r.reason));
    EXPECT_EQ(sm.output().state, before);
  }

  Config cfg;
  StateMachine sm;
  std::int64_t now_ns = 1'000'000'000;
  Eigen::Vector3d pos{0.5, -0.5, 0.0};
  Eigen::Vector3d vel{0.0, 0.0, 0.0};
};

// ---- transitions -----------------------------------------------------------------------------

TEST_F(FlightTest, StartsDisarmedWithMotorsOff) {
  EXPECT_EQ(sm.output().state, State::kDisarmed);
  EXPECT_EQ(sm.output().action, Action::kMotorsOff);
  EXPECT_EQ(sm.output().transitions, 0u);
}

TEST_F(FlightTest, ArmPassesPreflightAndIdles) {
  const auto r = cmd(Command::kArm);
  EXPECT_TRUE(r.accepted);
  EXPECT_EQ(r.reason, Reason::kArmCommand);
  EXPECT_EQ(sm.output().state, State::kArmed);
  EXPECT_EQ(sm.output().action, Action::kIdle);
  EXPECT_EQ(sm.output().last.from, State::kDisarmed);
  EXPECT_EQ(sm.output().last.to, State::kArmed);
  EXPECT_EQ(sm.output().last.reason, Reason::kArmCommand);
  EXPECT_EQ(sm.output().last.stamp_ns, now_ns);
  EXPECT_EQ(sm.output().transitions, 1u);
}

TEST_F(FlightTest, DisarmFromArmed) {
  to_armed();
  const auto r = cmd(Command::kDisarm);
  EXPECT_TRUE(r.accepted);
  EXPECT_EQ(sm.output().state, State::kDisarmed);
  EXPECT_EQ(sm.output().last.reason, Reason::kDisarmCommand);
  EXPECT_EQ(sm.output().action, Action::kMotorsOff);
}

TEST_F(FlightTest, TakeoffTargetsTakeoffHeightAboveTheGround) {
  pos.z() = 0.03;
  to_armed();
  const auto r = cmd(Command::kTakeoff);
  EXPECT_TRUE(r.accepted);
  EXPECT_EQ(sm.output().state, State::kTakeoff);
  EXPECT_EQ(sm.output().action, Action::kTrack);
  EXPECT_EQ(sm.output().target, Target::kTakeoff);
  EXPECT_DOUBLE_EQ(sm.output().point_W_m.z(), 0.03 + cfg.takeoff_height_m);
  EXPECT_DOUBLE_EQ(sm.output().point_W_m.x(), 0.5);
  EXPECT_DOUBLE_EQ(sm.output().ground_z_m, 0.03);
}

TEST_F(FlightTest, TakeoffReachedOnlyWithinTolerance) {
  to_takeoff();
  pos.z() = 1.2 - 0.06;
  run(good());
  EXPECT_EQ(sm.output().state, State::kTakeoff);
  pos.z() = 1.2 - 0.04;
  run(good());
  EXPECT_EQ(sm.output().state, State::kHold);
  EXPECT_EQ(sm.output().last.reason, Reason::kTakeoffReached);
  EXPECT_EQ(sm.output().target, Target::kHold);
  EXPECT_DOUBLE_EQ(sm.output().point_W_m.z(), 1.2);
}

TEST_F(FlightTest, MissionFromHoldAndBackOnCompletion) {
  to_hold();
  const auto r = cmd(Command::kMission);
  EXPECT_TRUE(r.accepted);
  EXPECT_EQ(sm.output().state, State::kMission);
  EXPECT_EQ(sm.output().target, Target::kMission);
  auto in = good();
  run(in);
  EXPECT_EQ(sm.output().state, State::kMission);
  in.mission_complete = true;
  run(in);
  EXPECT_EQ(sm.output().state, State::kHold);
  EXPECT_EQ(sm.output().last.reason, Reason::kMissionComplete);
}

TEST_F(FlightTest, HoldFromMissionHoldsWhereTheVehicleIs) {
  to_mission();
  pos = {1.0, 1.0, 1.1};
  const auto r = cmd(Command::kHold);
  EXPECT_TRUE(r.accepted);
  EXPECT_EQ(sm.output().state, State::kHold);
  EXPECT_EQ(sm.output().point_W_m, pos);
}

TEST_F(FlightTest, HoldFromTakeoffAndFromLand) {
  to_takeoff();
  EXPECT_TRUE(cmd(Command::kHold).accepted);
  EXPECT_EQ(sm.output().state, State::kHold);
  ASSERT_TRUE(cmd(Command::kLand).accepted);
  EXPECT_TRUE(cmd(Command::kHold).accepted);
  EXPECT_EQ(sm.output().state, State::kHold);
}

TEST_F(FlightTest, LandDescendsBelowCurrentPointToTheGround) {
  to_hold();
  pos = {0.7, 0.1, 1.2};
  ASSERT_TRUE(cmd(Command::kLand).accepted);
  EXPECT_EQ(sm.output().state, State::kLand);
  EXPECT_EQ(sm.output().target, Target::kLand);
  EXPECT_DOUBLE_EQ(sm.output().point_W_m.x(), 0.7);
  EXPECT_DOUBLE_EQ(sm.output().point_W_m.z(), sm.output().ground_z_m);
}

TEST_F(FlightTest, LandedNeedsLowStillAndTime) {
  to_land();
  pos.z() = cfg.landed_height_m + 0.01;
  run(good(), 1000 * kMs);
  EXPECT_EQ(sm.output().state, State::kLand);  // too high
  pos.z() = 0.02;
  vel.z() = -0.2;
  run(good(), 1000 * kMs);
  EXPECT_EQ(sm.output().state, State::kLand);  // too fast
  vel.z() = 0.0;
  run(good());
  run(good(), 400 * kMs);
  EXPECT_EQ(sm.output().state, State::kLand);  // not long enough (0.4 s < 0.5 s)
  run(good(), 100 * kMs);
  EXPECT_EQ(sm.output().state, State::kDisarmed);
  EXPECT_EQ(sm.output().last.reason, Reason::kLanded);
  EXPECT_EQ(sm.output().action, Action::kMotorsOff);
}

TEST_F(FlightTest, KillFromEveryStateStopsTheMotors) {
  for (State s : {State::kDisarmed, State::kArmed, State::kTakeoff, State::kHold, State::kMission, State::kLand}) {
    SCOPED_TRACE(to_string(s));
    sm = StateMachine(cfg);
    pos = {0.5, -0.5, 0.0};
    to_state(s);
    const auto r = cmd(Command::kKill);
    EXPECT_TRUE(r.accepted);
    EXPECT_EQ(r.reason, Reason::kKillCommand);
    EXPECT_EQ(sm.output().state, State::kKilled);
    EXPECT_EQ(sm.output().action, Action::kMotorsOff);
    EXPECT_EQ(sm.output().last.from, s);
    EXPECT_EQ(sm.output().last.reason, Reason::kKillCommand);
  }
}

TEST_F(FlightTest, KillWorksEvenWithEveryInputBad) {
  to_hold();
  Inputs bad;  // nothing received, nothing online
  bad.now_ns = now_ns;
  EXPECT_TRUE(sm.command(Command::kKill, bad).accepted);
  EXPECT_EQ(sm.output().state, State::kKilled);
}

TEST_F(FlightTest, DisarmResetsKilled) {
  to_killed();
  EXPECT_TRUE(cmd(Command::kDisarm).accepted);
  EXPECT_EQ(sm.output().state, State::kDisarmed);
}

TEST_F(FlightTest, KilledStaysKilledOnStep) {
  to_hold();
  to_killed();
  run(good());
  EXPECT_EQ(sm.output().state, State::kKilled);
  EXPECT_EQ(sm.output().action, Action::kMotorsOff);
}

// The full command table: what each state accepts, and the reason for everything else.
TEST_F(FlightTest, CommandTableEveryStateEveryCommand) {
  using P = std::pair<State, Command>;
  const std::map<P, State> accepted = {
      {{State::kDisarmed, Command::kArm}, State::kArmed},
      {{State::kArmed, Command::kDisarm}, State::kDisarmed},
      {{State::kArmed, Command::kTakeoff}, State::kTakeoff},
      {{State::kTakeoff, Command::kHold}, State::kHold},
      {{State::kTakeoff, Command::kLand}, State::kLand},
      {{State::kHold, Command::kMission}, State::kMission},
      {{State::kHold, Command::kLand}, State::kLand},
      {{State::kMission, Command::kHold}, State::kHold},
      {{State::kMission, Command::kLand}, State::kLand},
      {{State::kLand, Command::kHold}, State::kHold},
      {{State::kKilled, Command::kDisarm}, State::kDisarmed},
  };
  const std::map<P, Reason> rejected = {
      {{State::kDisarmed, Command::kDisarm}, Reason::kRejectAlreadyInState},
      {{State::kDisarmed, Command::kTakeoff}, Reason::kRejectNotArmed},
      {{State::kDisarmed, Command::kHold}, Reason::kRejectNotFlying},
      {{State::kDisarmed, Command::kMission}, Reason::kRejectNotFlying},
      {{State::kDisarmed, Command::kLand}, Reason::kRejectNotFlying},
      {{State::kArmed, Command::kArm}, Reason::kRejectNotDisarmed},
      {{State::kArmed, Command::kHold}, Reason::kRejectNotFlying},
      {{State::kArmed, Command::kMission}, Reason::kRejectNotFlying},
      {{State::kArmed, Command::kLand}, Reason::kRejectNotFlying},
      {{State::kTakeoff, Command::kArm}, Reason::kRejectNotDisarmed},
      {{State::kTakeoff, Command::kDisarm}, Reason::kRejectFlying},
      {{State::kTakeoff, Command::kTakeoff}, Reason::kRejectFlying},
      {{State::kTakeoff, Command::kMission}, Reason::kRejectNotHolding},
      {{State::kHold, Command::kArm}, Reason::kRejectNotDisarmed},
      {{State::kHold, Command::kDisarm}, Reason::kRejectFlying},
      {{State::kHold, Command::kTakeoff}, Reason::kRejectFlying},
      {{State::kHold, Command::kHold}, Reason::kRejectAlreadyInState},
      {{State::kMission, Command::kArm}, Reason::kRejectNotDisarmed},
      {{State::kMission, Command::kDisarm}, Reason::kRejectFlying},
      {{State::kMission, Command::kTakeoff}, Reason::kRejectFlying},
      {{State::kMission, Command::kMission}, Reason::kRejectAlreadyInState},
      {{State::kLand, Command::kArm}, Reason::kRejectNotDisarmed},
      {{State::kLand, Command::kDisarm}, Reason::kRejectFlying},
      {{State::kLand, Command::kTakeoff}, Reason::kRejectFlying},
      {{State::kLand, Command::kMission}, Reason::kRejectNotHolding},
      {{State::kLand, Command::kLand}, Reason::kRejectAlreadyInState},
      {{State::kKilled, Command::kArm}, Reason::kRejectKilled},
      {{State::kKilled, Command::kTakeoff}, Reason::kRejectKilled},
      {{State::kKilled, Command::kHold}, Reason::kRejectKilled},
      {{State::kKilled, Command::kMission}, Reason::kRejectKilled},
      {{State::kKilled, Command::kLand}, Reason::kRejectKilled},
  };
  const State states[] = {State::kDisarmed, State::kArmed, State::kTakeoff, State::kHold,
                          State::kMission, State::kLand, State::kKilled};
  const Command commands[] = {Command::kArm, Command::kDisarm, Command::kTakeoff, Command::kHold,
                              Command::kMission, Command::kLand};
  for (State s : states) {
    for (Command c : commands) {
      SCOPED_TRACE(std::string(to_string(s)) + " + " + to_string(c));
      sm = StateMachine(cfg);
      pos = {0.5, -0.5, 0.0};
      to_state(s);
      const auto it = accepted.find({s, c});
      if (it != accepted.end()) {
        const auto r = cmd(c);
        EXPECT_TRUE(r.accepted) << to_string(r.reason);
        EXPECT_FALSE(is_rejection(r.reason));
        EXPECT_EQ(sm.output().state, it->second);
        EXPECT_EQ(sm.output().last.from, s);
      } else {
        ASSERT_TRUE(rejected.count({s, c})) << "table misses this pair";
        expect_reject(c, good(), rejected.at({s, c}));
      }
    }
  }
}

// ---- pre-flight checks -----------------------------------------------------------------------

TEST_F(FlightTest, ArmRejectedWithoutAnyMocap) {
  auto in = good();
  in.mocap_received = false;
  expect_reject(Command::kArm, in, Reason::kRejectMocapNever);
}

TEST_F(FlightTest, ArmMocapAgeThresholdIs100ms) {
  auto in = good();
  in.mocap_age_ns = 100 * kMs;
  EXPECT_TRUE(sm.command(Command::kArm, in).accepted);
  sm = StateMachine(cfg);
  in.mocap_age_ns = 101 * kMs;
  expect_reject(Command::kArm, in, Reason::kRejectMocapStale);
}

TEST_F(FlightTest, ArmMocapRateWindow) {
  auto in = good();
  in.mocap_rate_hz = 79.9;
  expect_reject(Command::kArm, in, Reason::kRejectMocapRate);
  in.mocap_rate_hz = 120.1;
  expect_reject(Command::kArm, in, Reason::kRejectMocapRate);
  in.mocap_rate_hz = std::numeric_limits<double>::quiet_NaN();
  expect_reject(Command::kArm, in, Reason::kRejectMocapRate);
  in.mocap_rate_hz = 80.0;
  EXPECT_TRUE(sm.command(Command::kArm, in).accepted);
}

TEST_F(FlightTest, ArmRejectedWithNaNPose) {
  auto in = good();
  in.pos_W_m.x() = std::numeric_limits<double>::quiet_NaN();
  expect_reject(Command::kArm, in, Reason::kRejectMocapStale);
}

TEST_F(FlightTest, ArmRejectedWithAttitudeOffline) {
  auto in = good();
  in.attitude_online = false;
  expect_reject(Command::kArm, in, Reason::kRejectAttitudeOffline);
}

TEST_F(FlightTest, ArmRejectedWithEscOffline) {
  auto in = good();
  in.escs_online = false;
  expect_reject(Command::kArm, in, Reason::kRejectEscOffline);
}

TEST_F(FlightTest, ArmRejectedWithEscUnhealthy) {
  auto in = good();
  in.escs_healthy = false;
  expect_reject(Command::kArm, in, Reason::kRejectEscUnhealthy);
}

TEST_F(FlightTest, ArmRejectedOutsideGeofence) {
  auto in = good();
  in.pos_W_m.x() = 3.01;
  expect_reject(Command::kArm, in, Reason::kRejectOutsideGeofence);
}

TEST_F(FlightTest, TakeoffRechecksPreflight) {
  to_armed();
  auto in = good();
  in.escs_healthy = false;
  expect_reject(Command::kTakeoff, in, Reason::kRejectEscUnhealthy);
}

TEST_F(FlightTest, MissionRejectedWithoutMission) {
  to_hold();
  auto in = good();
  in.mission_loaded = false;
  expect_reject(Command::kMission, in, Reason::kRejectNoMission);
}

TEST_F(FlightTest, ArmedDisarmsWhenAChecksFailsOnTheGround) {
  to_armed();
  auto in = good();
  in.escs_online = false;
  run(in);
  EXPECT_EQ(sm.output().state, State::kDisarmed);
  EXPECT_EQ(sm.output().last.reason, Reason::kEscFailureStop);
}

// ---- failsafes -------------------------------------------------------------------------------

TEST_F(FlightTest, MocapStaleAt100msDescendsLevelAndKeepsState) {
  to_mission();
  auto in = good();
  in.mocap_age_ns = 100 * kMs;
  run(in);
  EXPECT_EQ(sm.output().failsafe, Failsafe::kNone);
  EXPECT_EQ(sm.output().action, Action::kTrack);
  in.mocap_age_ns = 101 * kMs;
  run(in);
  EXPECT_EQ(sm.output().state, State::kMission);
  EXPECT_EQ(sm.output().failsafe, Failsafe::kMocapStale);
  EXPECT_EQ(sm.output().action, Action::kLevelDescend);
  EXPECT_EQ(sm.output().last.reason, Reason::kMocapStale);
}

TEST_F(FlightTest, MocapRecoveredBefore500msResumes) {
  to_mission();
  auto in = good();
  in.mocap_age_ns = 400 * kMs;
  run(in);
  ASSERT_EQ(sm.output().action, Action::kLevelDescend);
  run(good());
  EXPECT_EQ(sm.output().state, State::kMission);
  EXPECT_EQ(sm.output().failsafe, Failsafe::kNone);
  EXPECT_EQ(sm.output().action, Action::kTrack);
  EXPECT_EQ(sm.output().target, Target::kMission);
  EXPECT_EQ(sm.output().last.reason, Reason::kMocapRecovered);
}

TEST_F(FlightTest, HoldRejectedWhileMocapStale) {
  to_mission();
  auto in = good();
  in.mocap_age_ns = 200 * kMs;
  run(in);
  expect_reject(Command::kHold, in, Reason::kRejectFailsafeActive);
}

TEST_F(FlightTest, MocapLostAfter500msLandsBlindThenStops) {
  to_hold();  // at z = 1.2 above ground 0
  auto in = good();
  in.mocap_age_ns = 500 * kMs;
  run(in);
  EXPECT_EQ(sm.output().state, State::kHold);
  EXPECT_EQ(sm.output().failsafe, Failsafe::kMocapStale);
  in.mocap_age_ns = 501 * kMs;
  run(in);
  EXPECT_EQ(sm.output().state, State::kLand);
  EXPECT_EQ(sm.output().failsafe, Failsafe::kMocapLost);
  EXPECT_EQ(sm.output().action, Action::kLevelDescend);
  EXPECT_EQ(sm.output().last.reason, Reason::kMocapLost);
  // 1.2 m at 0.3 m/s = 4 s, plus a 2 s margin.
  run(in, 5990 * kMs);
  EXPECT_EQ(sm.output().state, State::kLand);
  run(in, 20 * kMs);
  EXPECT_EQ(sm.output().state, State::kDisarmed);
  EXPECT_EQ(sm.output().last.reason, Reason::kBlindLandingComplete);
  EXPECT_EQ(sm.output().action, Action::kMotorsOff);
}

TEST_F(FlightTest, MocapBackDuringBlindLandingFinishesUnderPositionControl) {
  to_hold();
  auto in = good();
  in.mocap_age_ns = 600 * kMs;
  run(in);
  ASSERT_EQ(sm.output().state, State::kLand);
  pos = {0.6, -0.4, 0.8};
  run(good());
  EXPECT_EQ(sm.output().state, State::kLand);
  EXPECT_EQ(sm.output().action, Action::kTrack);
  EXPECT_EQ(sm.output().target, Target::kLand);
  EXPECT_DOUBLE_EQ(sm.output().point_W_m.x(), 0.6);
  EXPECT_EQ(sm.output().last.reason, Reason::kMocapRecovered);
}

TEST_F(FlightTest, LandCommandDuringStaleMocapTakesEffectWhenPositionReturns) {
  to_mission();
  auto in = good();
  in.mocap_age_ns = 200 * kMs;
  run(in);
  ASSERT_TRUE(sm.command(Command::kLand, in).accepted);
  EXPECT_EQ(sm.output().action, Action::kLevelDescend);
  run(good());
  EXPECT_EQ(sm.output().state, State::kLand);
  EXPECT_EQ(sm.output().action, Action::kTrack);
  EXPECT_EQ(sm.output().target, Target::kLand);
}

TEST_F(FlightTest, NaNPoseInFlightCountsAsStale) {
  to_hold();
  auto in = good();
  in.pos_W_m.z() = std::numeric_limits<double>::quiet_NaN();
  in.mocap_age_ns = 0;
  run(in);
  EXPECT_EQ(sm.output().failsafe, Failsafe::kMocapStale);
  EXPECT_EQ(sm.output().action, Action::kLevelDescend);
}

/// Motors mode (the default Config): inputs with the ahrs.Solution `age_ms` old (stale beyond
/// can.ahrs_timeout_ms, i.e. attitude_online false, from 100 ms on).
Inputs motors_ahrs(Inputs in, double age_ms) {
  in.ahrs_age_ns = static_cast<std::int64_t>(age_ms * 1e6);
  in.attitude_online = age_ms <= 100.0;
  return in;
}

TEST_F(FlightTest, MotorsModeAhrsLateIsAWarningWhileTheLoopFliesOnMocap) {
  to_mission();
  run(motors_ahrs(good(), 150));
  EXPECT_EQ(sm.output().state, State::kMission) << "a late ahrs.Solution alone changes nothing";
  EXPECT_TRUE(sm.output().ahrs_late);
  EXPECT_EQ(sm.output().ahrs_late_events, 1u);
  run(motors_ahrs(good(), 5));
  EXPECT_FALSE(sm.output().ahrs_late);
}

TEST_F(FlightTest, MotorsModeAhrsLateHoldsThenLandsOnTheMocapOrientation) {
  to_mission();
  pos.x() = 0.7;
  run(motors_ahrs(good(), 500));
  EXPECT_EQ(sm.output().state, State::kMission);
  run(motors_ahrs(good(), 501));
  EXPECT_EQ(sm.output().state, State::kHold);
  EXPECT_EQ(sm.output().last.reason, Reason::kAhrsLateMocapHold);
  run(motors_ahrs(good(), 1501));
  EXPECT_EQ(sm.output().state, State::kLand);
  EXPECT_EQ(sm.output().failsafe, Failsafe::kAhrsLate);
  EXPECT_EQ(sm.output().action, Action::kTrack) << "a controlled landing, motors running";
  EXPECT_EQ(sm.output().target, Target::kLand);
  EXPECT_DOUBLE_EQ(sm.output().point_W_m.x(), 0.7) << "lands where it is";
  EXPECT_EQ(sm.output().last.reason, Reason::kAhrsLostMocapLand);
  EXPECT_TRUE(is_failsafe(Reason::kAhrsLateMocapHold));
  EXPECT_TRUE(is_failsafe(Reason::kAhrsLostMocapLand));
  run(motors_ahrs(good(), 5));
  EXPECT_EQ(sm.output().state, State::kLand) << "the ahrs back: the landing goes on";
}

TEST_F(FlightTest, MotorsModeAhrsAndMocapBothGoneStopsTheMotors) {
  to_mission();
  auto in = motors_ahrs(good(), 150);
  in.mocap_age_ns = static_cast<std::int64_t>(cfg.mocap_lost_ms * kMs) + kMs;  // mocap lost too
  run(in);
  EXPECT_EQ(sm.output().state, State::kDisarmed);
  EXPECT_EQ(sm.output().failsafe, Failsafe::kAttitudeOffline);
  EXPECT_EQ(sm.output().action, Action::kMotorsOff);
  EXPECT_EQ(sm.output().last.reason, Reason::kAttitudeOffline);
}

TEST_F(FlightTest, MotorsModeAhrsStaleAndMocapStaleButNotLostFliesOn) {
  to_mission();
  auto in = motors_ahrs(good(), 150);
  in.mocap_age_ns = static_cast<std::int64_t>(cfg.mocap_lost_ms * kMs) - kMs;  // stale, not lost
  run(in);
  EXPECT_EQ(sm.output().state, State::kMission) << "levelled while mocap is stale, not stopped";
  EXPECT_EQ(sm.output().action, Action::kLevelDescend);
}

TEST_F(FlightTest, EscFailureLandsByDefault) {
  to_mission();
  auto in = good();
  in.escs_online = false;
  run(in);
  EXPECT_EQ(sm.output().state, State::kLand);
  EXPECT_EQ(sm.output().failsafe, Failsafe::kEscFailure);
  EXPECT_EQ(sm.output().target, Target::kLand);
  EXPECT_EQ(sm.output().last.reason, Reason::kEscFailureLand);
  // The landing completes even though the ESC stays offline.
  pos.z() = 0.0;
  in = good();
  in.escs_online = false;
  run(in);
  run(in, 600 * kMs);
  EXPECT_EQ(sm.output().state, State::kDisarmed);
  EXPECT_EQ(sm.output().last.reason, Reason::kLanded);
}

class FlightStopOnEsc : public FlightTest {
 protected:
  static Config stop_config() {
    Config c;
    c.esc_failure_action = EscFailureAction::kStop;
    return c;
  }
  FlightStopOnEsc() : FlightTest(stop_config()) {}
};

TEST_F(FlightStopOnEsc, EscFailureStopsWhenConfigured) {
  to_hold();
  auto in = good();
  in.escs_healthy = false;
  run(in);
  EXPECT_EQ(sm.output().state, State::kDisarmed);
  EXPECT_EQ(sm.output().action, Action::kMotorsOff);
  EXPECT_EQ(sm.output().last.reason, Reason::kEscFailureStop);
}

// ---- attitude mode: the flight controller's ahrs.Solution, graded --------------------------

class FlightAttitudeMode : public FlightTest {
 protected:
  static Config attitude_config() {
    Config c;
    c.attitude_by_fc = true;
    return c;
  }
  FlightAttitudeMode() : FlightTest(attitude_config()) {}
  /// Healthy inputs with the flight controller's NodeStatus current and ahrs `age_ms` old.
  Inputs with_ahrs(double age_ms, bool node_online = true) const {
    Inputs in = good();
    in.ahrs_age_ns = static_cast<std::int64_t>(age_ms * 1e6);
    in.fc_node_online = node_online;
    in.attitude_online = node_online && age_ms <= cfg.ahrs_late_ms;
    return in;
  }
};

TEST_F(FlightAttitudeMode, LateAhrsIsAWarningAndACounterOnly) {
  to_mission();
  run(with_ahrs(5));
  EXPECT_FALSE(sm.output().ahrs_late);
  run(with_ahrs(100));  // at the threshold: not late
  EXPECT_FALSE(sm.output().ahrs_late);
  run(with_ahrs(101));
  EXPECT_TRUE(sm.output().ahrs_late);
  EXPECT_EQ(sm.output().ahrs_late_events, 1u);
  run(with_ahrs(499));
  EXPECT_EQ(sm.output().state, State::kMission) << "a late ahrs.Solution never stops the motors by itself";
  EXPECT_EQ(sm.output().action, Action::kTrack);
  EXPECT_EQ(sm.output().failsafe, Failsafe::kNone);
  run(with_ahrs(4));
  EXPECT_FALSE(sm.output().ahrs_late);
  run(with_ahrs(150));
  EXPECT_EQ(sm.output().ahrs_late_events, 2u) << "each time it becomes late counts once";
  EXPECT_EQ(sm.output().state, State::kMission);
}

TEST_F(FlightAttitudeMode, AhrsLateBeyondTheHoldLimitHoldsAndIsResumable) {
  to_mission();
  pos = Eigen::Vector3d(0.7, -0.2, 1.1);
  run(with_ahrs(500));
  EXPECT_EQ(sm.output().state, State::kMission);
  run(with_ahrs(501));
  EXPECT_EQ(sm.output().state, State::kHold);
  EXPECT_EQ(sm.output().failsafe, Failsafe::kAhrsLate);
  EXPECT_EQ(sm.output().last.reason, Reason::kAhrsLateHold);
  EXPECT_EQ(sm.output().target, Target::kHold);
  EXPECT_EQ(sm.output().point_W_m, pos) << "holds where it is";
  EXPECT_TRUE(is_failsafe(Reason::kAhrsLateHold));
  expect_reject(Command::kMission, with_ahrs(600), Reason::kRejectFailsafeActive);
  run(with_ahrs(5));
  EXPECT_EQ(sm.output().failsafe, Failsafe::kNone) << "fresh again: the failsafe clears";
  EXPECT_EQ(sm.output().state, State::kHold) << "but the vehicle stays in HOLD until told";
  EXPECT_TRUE(sm.command(Command::kMission, with_ahrs(5)).accepted);
}

TEST_F(FlightAttitudeMode, AhrsLostBeyondTheLandLimitLandsAndKeepsLanding) {
  to_mission();
  run(with_ahrs(600));
  ASSERT_EQ(sm.output().state, State::kHold);
  run(with_ahrs(1500));
  EXPECT_EQ(sm.output().state, State::kHold);
  run(with_ahrs(1501));
  EXPECT_EQ(sm.output().state, State::kLand);
  EXPECT_EQ(sm.output().last.reason, Reason::kAhrsLostLand);
  EXPECT_EQ(sm.output().action, Action::kTrack) << "a controlled landing, motors running";
  const auto transitions = sm.output().transitions;
  run(with_ahrs(5));
  EXPECT_EQ(sm.output().state, State::kLand) << "a landing goes on when ahrs comes back";
  EXPECT_EQ(sm.output().transitions, transitions);
}

TEST_F(FlightAttitudeMode, MotorsStopOnlyWhenTheFlightControllerIsSilentOnBothStreams) {
  to_mission();
  run(with_ahrs(4999, false));
  EXPECT_EQ(sm.output().state, State::kLand) << "NodeStatus silent, ahrs 5 s old: landing, not stopped";
  run(with_ahrs(8000, true));
  EXPECT_EQ(sm.output().state, State::kLand) << "NodeStatus current: alive, however old its ahrs";
  run(with_ahrs(5001, false));
  EXPECT_EQ(sm.output().state, State::kDisarmed);
  EXPECT_EQ(sm.output().action, Action::kMotorsOff);
  EXPECT_EQ(sm.output().failsafe, Failsafe::kAttitudeOffline);
  EXPECT_EQ(sm.output().last.reason, Reason::kAttitudeOffline);
}

TEST_F(FlightAttitudeMode, AWholeBusUnheardIsNoSilenceOfTheFlightController) {
  // A flood drowns every frame for 5.1 s (seen in the guest's fault matrix): no ahrs.Solution, no
  // NodeStatus, no ESC report. The FC flies on by its own failsafe; lfcd lands, never stops.
  to_mission();
  for (int i = 1; i <= 510; ++i) {
    Inputs in = with_ahrs(10.0 * i, i < 300);
    in.escs_online = false;
    run(in);
  }
  EXPECT_EQ(sm.output().state, State::kLand);
  // The bus heard again (the ESCs first, the FC 0.9 s later): still no stop.
  for (int i = 1; i <= 90; ++i) run(with_ahrs(5100.0 + 10.0 * i, false));
  EXPECT_EQ(sm.output().state, State::kLand) << "the FC's silence counts on a heard bus only";
  run(with_ahrs(5, true));
  EXPECT_EQ(sm.output().state, State::kLand) << "the FC back: the landing goes on";
  // Silent for good on a heard bus: fc_lost_ms after the bus came back, the motors stop.
  for (int i = 1; i <= 499; ++i) run(with_ahrs(10.0 * i, false));
  EXPECT_EQ(sm.output().state, State::kLand);
  run(with_ahrs(5001, false), 20 * kMs);
  EXPECT_EQ(sm.output().state, State::kDisarmed);
  EXPECT_EQ(sm.output().last.reason, Reason::kAttitudeOffline);
}

TEST_F(FlightAttitudeMode, AStallOfAFewHundredMillisecondsLeavesTheMissionFlying) {
  // The stall that once stopped the motors at 1.2 m: every thread late by 112 ms.
  to_mission();
  for (int i = 0; i < 12; ++i) run(with_ahrs(5.0 + 10.0 * i));
  run(with_ahrs(117));
  run(with_ahrs(3));
  EXPECT_EQ(sm.output().state, State::kMission);
  EXPECT_EQ(sm.output().action, Action::kTrack);
  EXPECT_EQ(sm.output().ahrs_late_events, 1u);
}

TEST_F(FlightAttitudeMode, OnTheGroundArmedAhrsLateStillDisarms) {
  to_armed();
  run(with_ahrs(150));
  EXPECT_EQ(sm.output().state, State::kDisarmed);
  EXPECT_EQ(sm.output().last.reason, Reason::kAttitudeOffline);
}

TEST(FlightConfig, AhrsLimitsMustRise) {
  Config c;
  c.ahrs_hold_ms = 100.0;  // = ahrs_late_ms
  EXPECT_THROW(StateMachine{c}, std::invalid_argument);
  c = Config{};
  c.ahrs_land_ms = 400.0;
  EXPECT_THROW(StateMachine{c}, std::invalid_argument);
  c = Config{};
  c.fc_lost_ms = 1000.0;
  EXPECT_THROW(StateMachine{c}, std::invalid_argument);
}

// The shipped limit of missed deadlines per loop and window (the tests scale with it).
const std::uint64_t kLimit = Config{}.deadline_miss_limit;

TEST_F(FlightTest, DeadlineMissBurstsInConsecutiveWindowsLand) {
  to_mission();
  auto in = good();
  run(in);
  in.loop_misses[1] = kLimit;  // the limit: allowed
  run(in, 100 * kMs);
  EXPECT_EQ(sm.output().state, State::kMission);
  EXPECT_EQ(sm.output().deadline_bursts, 0u);
  // Window 1: a burst (limit + 1 in one loop), then windows 2 and 3 each with one: LAND on the third.
  for (int w = 1; w <= 3; ++w) {
    in.loop_misses[1] += kLimit + 1;
    run(in, 100 * kMs);
    EXPECT_EQ(sm.output().deadline_bursts, static_cast<std::uint32_t>(w));
    if (w < 3) {
      EXPECT_EQ(sm.output().state, State::kMission) << "burst " << w << " is a warning only";
      run(in, 1000 * kMs);  // the window ends
    }
  }
  EXPECT_EQ(sm.output().state, State::kLand);
  EXPECT_EQ(sm.output().failsafe, Failsafe::kDeadlineMisses);
  EXPECT_EQ(sm.output().last.reason, Reason::kDeadlineMisses);
}

TEST_F(FlightTest, ADeadlineMissBurstFromOneStallIsAWarningOnly) {
  // One stall of every thread: a dozen misses at once, then a quiet window resets the streak.
  to_mission();
  auto in = good();
  run(in);
  in.loop_misses[0] = kLimit + 7;
  run(in, 100 * kMs);
  run(in, 1000 * kMs);
  run(in, 1000 * kMs);  // a quiet window
  in.loop_misses[0] = 2 * (kLimit + 7);
  run(in, 100 * kMs);
  run(in, 1000 * kMs);
  in.loop_misses[0] = 3 * (kLimit + 7);
  run(in, 100 * kMs);
  EXPECT_EQ(sm.output().state, State::kMission);
  EXPECT_EQ(sm.output().deadline_bursts, 3u);
  EXPECT_EQ(sm.output().failsafe, Failsafe::kNone);
}

TEST_F(FlightTest, StallsOfEveryLoopAtOnceCountOncePerLoopNotSummed) {
  // Whole-machine stalls every window (the emulated guest on a busy host): each of the four
  // loops misses half the limit a window, twice the limit in all. Judged per loop that is within
  // the limit: no burst, no landing; summed it would have landed in the third window.
  to_mission();
  auto in = good();
  run(in);
  for (int w = 0; w < 5; ++w) {
    for (std::size_t loop = 0; loop < 4; ++loop) in.loop_misses[loop] += kLimit / 2;
    run(in, 100 * kMs);
    run(in, 1000 * kMs);
  }
  EXPECT_EQ(sm.output().state, State::kMission);
  EXPECT_EQ(sm.output().deadline_bursts, 0u);
  // The same stalls with one loop overloaded besides (over the limit each window): LAND.
  for (int w = 0; w < 3; ++w) {
    for (std::size_t loop = 0; loop < 4; ++loop) in.loop_misses[loop] += kLimit / 2;
    in.loop_misses[3] += kLimit / 2 + 1;
    run(in, 100 * kMs);
    run(in, 1000 * kMs);
  }
  EXPECT_EQ(sm.output().state, State::kLand);
  EXPECT_EQ(sm.output().last.reason, Reason::kDeadlineMisses);
}

class FlightLandOnFirstBurst : public FlightTest {
 protected:
  static Config first_burst() {
    Config c;
    c.deadline_land_windows = 1;
    return c;
  }
  FlightLandOnFirstBurst() : FlightTest(first_burst()) {}
};

TEST_F(FlightLandOnFirstBurst, OneWindowLandsWhenConfigured) {
  to_mission();
  auto in = good();
  run(in);
  in.loop_misses[2] = kLimit + 1;
  run(in, 100 * kMs);
  EXPECT_EQ(sm.output().state, State::kLand);
  EXPECT_EQ(sm.output().last.reason, Reason::kDeadlineMisses);
}

TEST_F(FlightTest, DeadlineMissesSpreadOverWindowsAreTolerated) {
  to_mission();
  auto in = good();
  for (int i = 0; i < 20; ++i) {
    in.loop_misses[0] += kLimit / 2;
    run(in, 1100 * kMs);
  }
  EXPECT_EQ(sm.output().state, State::kMission);
}

TEST_F(FlightTest, GeofenceBreachHoldsAtTheFenceThenLands) {
  to_mission();
  pos = {3.2, 0.4, 1.2};
  run(good());
  EXPECT_EQ(sm.output().state, State::kHold);
  EXPECT_EQ(sm.output().failsafe, Failsafe::kGeofence);
  EXPECT_EQ(sm.output().last.reason, Reason::kGeofenceBreach);
  EXPECT_DOUBLE_EQ(sm.output().point_W_m.x(), 3.0);
  EXPECT_DOUBLE_EQ(sm.output().point_W_m.y(), 0.4);
  expect_reject(Command::kMission, good(), Reason::kRejectFailsafeActive);
  run(good(), 1990 * kMs);
  EXPECT_EQ(sm.output().state, State::kHold);
  run(good(), 20 * kMs);
  EXPECT_EQ(sm.output().state, State::kLand);
  EXPECT_EQ(sm.output().last.reason, Reason::kGeofenceHoldElapsed);
  EXPECT_DOUBLE_EQ(sm.output().point_W_m.x(), 3.0);
}

TEST_F(FlightTest, GeofenceAltitudeCeiling) {
  to_hold();
  pos.z() = 2.51;
  run(good());
  EXPECT_EQ(sm.output().failsafe, Failsafe::kGeofence);
  EXPECT_DOUBLE_EQ(sm.output().point_W_m.z(), 2.5);
}

TEST_F(FlightTest, ArmClearsThePreviousFailsafe) {
  to_mission();
  auto in = motors_ahrs(good(), 150);
  in.mocap_age_ns = static_cast<std::int64_t>(cfg.mocap_lost_ms * kMs) + kMs;
  run(in);
  ASSERT_EQ(sm.output().failsafe, Failsafe::kAttitudeOffline);
  pos.z() = 0.0;
  ASSERT_TRUE(cmd(Command::kArm).accepted);
  EXPECT_EQ(sm.output().failsafe, Failsafe::kNone);
}

TEST_F(FlightTest, EveryTransitionOfAStepIsKeptNotOnlyTheLast) {
  // A stall: in one step the ahrs went stale (LAND on the mocap orientation) and mocap too
  // (levelled): both are reported, in order.
  to_mission();
  const std::uint32_t seen = sm.output().transitions;
  auto in = motors_ahrs(good(), 1501);
  in.mocap_age_ns = static_cast<std::int64_t>(cfg.mocap_stale_ms * kMs) + kMs;
  run(in);
  std::array<Transition, Output::kRecent> got{};
  const std::size_t n = sm.output().transitions_since(seen, got);
  ASSERT_EQ(n, 2u);
  EXPECT_EQ(got[0].from, State::kMission);
  EXPECT_EQ(got[0].to, State::kLand);
  EXPECT_EQ(got[0].reason, Reason::kAhrsLostMocapLand);
  EXPECT_EQ(got[1].reason, Reason::kMocapStale);
  EXPECT_EQ(sm.output().transitions_since(sm.output().transitions, got), 0u);
  // More than kRecent since: the newest kRecent, oldest first, ending with the last.
  EXPECT_EQ(sm.output().transitions_since(0, got), std::min<std::size_t>(Output::kRecent, sm.output().transitions));
  EXPECT_EQ(got[std::min<std::size_t>(Output::kRecent, sm.output().transitions) - 1].reason, sm.output().last.reason);
}

TEST(FlightNames, FailsafeReasonsAreClassified) {
  EXPECT_TRUE(is_failsafe(Reason::kMocapStale));
  EXPECT_TRUE(is_failsafe(Reason::kGeofenceHoldElapsed));
  EXPECT_FALSE(is_failsafe(Reason::kLanded));
  EXPECT_FALSE(is_failsafe(Reason::kRejectNotArmed));
}

TEST(FlightNames, EveryReasonHasADistinctText) {
  std::set<std::string> seen;
  for (int r = 0; r <= static_cast<int>(Reason::kRejectUnknownCommand); ++r) {
    const std::string text = to_string(static_cast<Reason>(r));
    EXPECT_NE(text, "?") << r;
    EXPECT_TRUE(seen.insert(text).second) << "duplicate: " << text;
  }
}

TEST(FlightConfig, RejectsLostBeforeStale) {
  Config c;
  c.mocap_lost_ms = 50.0;
  try {
    StateMachine sm(c);
    FAIL() << "accepted a bad config";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "flight::Config.mocap_lost_ms: must be > mocap_stale_ms");
  }
}

TEST(FlightConfig, RejectsInvertedGeofence) {
  Config c;
  c.geofence_min_W_m.z() = 3.0;
  try {
    StateMachine sm(c);
    FAIL() << "accepted a bad config";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "flight::Config.geofence_max_W_m: must be finite and > geofence_min_W_m on every axis");
  }
}

// The constructor checks the same key table the loader reads through: a value outside a key's
// range is refused naming the key, even where no cross-key rule would catch it.
TEST(FlightConfig, ChecksEveryKeyOfItsTable) {
  for (const auto& k : Config::number_keys()) {
    Config c;
    c.*k.field = k.range.max * 2.0 + 1.0;
    try {
      StateMachine sm(c);
      ADD_FAILURE() << k.key << " = " << c.*k.field << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(std::string("flight::Config.") + k.key), std::string::npos) << e.what();
    }
  }
}

TEST(FlightConfig, ChecksEveryKeyOfItsIntegerTable) {
  test::expect_validation_refuses_each_key(Config::integer_keys(), Config{}, [](const Config& c) { StateMachine sm(c); },
                                           "flight::Config.");
}

}  // namespace
}  // namespace lfc::flight
