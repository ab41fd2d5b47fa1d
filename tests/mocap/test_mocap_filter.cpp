// The mocap chain without DDS: rejection of NaN, future, stale, out-of-order and implausible
// jumps (with counters), re-acquisition, NED conversion, the rate monitor's band, the Kalman
// velocity estimate and latency compensation against a known constant-velocity motion.
#include "lfc/mocap/filter.hpp"
#include "raw_pose.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace lfc::mocap {
namespace {

using test::kMs;
using test::kRealOffset;
using test::kT0;
using test::raw_at;

class MocapChain : public ::testing::Test {
 protected:
  MocapConfig cfg;
  MocapVerdict feed(MocapProcessor& p, const Eigen::Vector3d& pos, std::int64_t t, std::int64_t lat = 5 * kMs) {
    return p.process(raw_at(pos, t, lat), out);
  }
  MocapState out;
};

TEST_F(MocapChain, AcceptsAPlausibleStreamAndKeepsTheCaptureStamp) {
  MocapProcessor p(cfg);
  for (int i = 0; i < 10; ++i) {
    ASSERT_EQ(feed(p, {0.01 * i, 0, 1}, kT0 + i * 10 * kMs), MocapVerdict::Accepted);
  }
  EXPECT_EQ(out.capture_stamp_ns, kT0 + 90 * kMs);
  EXPECT_EQ(out.sent_realtime_ns, kT0 + 90 * kMs + kRealOffset);
  EXPECT_EQ(out.receive_ns, kT0 + 95 * kMs);
  EXPECT_NEAR(out.age_s, 0.005, 1e-9);
  EXPECT_EQ(out.seq, 10u);
  EXPECT_EQ(p.counters().accepted.load(), 10u);
  EXPECT_EQ(p.counters().received.load(), 10u);
}

TEST_F(MocapChain, RejectsNanPositionAndNonUnitQuaternion) {
  MocapProcessor p(cfg);
  EXPECT_EQ(feed(p, {std::numeric_limits<double>::quiet_NaN(), 0, 1}, kT0), MocapVerdict::Nan);
  RawPose r = raw_at({0, 0, 1}, kT0 + 10 * kMs, 5 * kMs);
  r.q = Eigen::Quaterniond(2.0, 0, 0, 0);  // |q| = 2
  EXPECT_EQ(p.process(r, out), MocapVerdict::Nan);
  r.q = Eigen::Quaterniond(std::numeric_limits<double>::infinity(), 0, 0, 0);
  EXPECT_EQ(p.process(r, out), MocapVerdict::Nan);
  EXPECT_EQ(p.counters().rejected_nan.load(), 3u);
  EXPECT_EQ(p.counters().accepted.load(), 0u);
}

TEST_F(MocapChain, RejectsStaleSamplesOlderThanMaxAge) {
  cfg.max_age_ms = 50;
  MocapProcessor p(cfg);
  EXPECT_EQ(feed(p, {0, 0, 1}, kT0, 51 * kMs), MocapVerdict::Stale);
  EXPECT_EQ(feed(p, {0, 0, 1}, kT0 + 10 * kMs, 49 * kMs), MocapVerdict::Accepted);
  EXPECT_EQ(p.counters().rejected_stale.load(), 1u);
}

TEST_F(MocapChain, RejectsCaptureStampsFromTheFuture) {
  cfg.max_future_ms = 5;
  MocapProcessor p(cfg);
  EXPECT_EQ(feed(p, {0, 0, 1}, kT0, -6 * kMs), MocapVerdict::Future);
  EXPECT_EQ(feed(p, {0, 0, 1}, kT0 + 10 * kMs, -4 * kMs), MocapVerdict::Accepted);
  EXPECT_EQ(p.counters().rejected_future.load(), 1u);
}

TEST_F(MocapChain, RejectsOutOfOrderAndRepeatedStamps) {
  MocapProcessor p(cfg);
  ASSERT_EQ(feed(p, {0, 0, 1}, kT0 + 20 * kMs), MocapVerdict::Accepted);
  EXPECT_EQ(feed(p, {0, 0, 1}, kT0 + 10 * kMs, 15 * kMs), MocapVerdict::OutOfOrder);
  EXPECT_EQ(feed(p, {0, 0, 1}, kT0 + 20 * kMs), MocapVerdict::OutOfOrder);
  EXPECT_EQ(feed(p, {0, 0, 1}, kT0 + 30 * kMs), MocapVerdict::Accepted);
  EXPECT_EQ(p.counters().rejected_out_of_order.load(), 2u);
}

TEST_F(MocapChain, RejectsImplausibleJumpsThenReacquiresAfterAGap) {
  cfg.max_speed_mps = 10;
  cfg.max_jump_m = 0.2;
  cfg.reacquire_after_ms = 250;
  MocapProcessor p(cfg);
  ASSERT_EQ(feed(p, {0, 0, 1}, kT0), MocapVerdict::Accepted);
  // 10 ms later: allowed 10 * 0.01 + 0.2 = 0.3 m.
  EXPECT_EQ(feed(p, {0.29, 0, 1}, kT0 + 10 * kMs), MocapVerdict::Accepted);
  EXPECT_EQ(feed(p, {1.5, 0, 1}, kT0 + 20 * kMs), MocapVerdict::Jump);
  EXPECT_EQ(feed(p, {1.5, 0, 1}, kT0 + 30 * kMs), MocapVerdict::Jump);
  EXPECT_EQ(p.counters().rejected_jump.load(), 2u);
  // No accepted sample for longer than reacquire_after_ms: the new position is taken as truth.
  EXPECT_EQ(feed(p, {1.5, 0, 1}, kT0 + 300 * kMs), MocapVerdict::Accepted);
  EXPECT_FALSE(out.vel_valid) << "the velocity filter restarts on re-acquisition";
  EXPECT_NEAR(out.pos_W_m[0], 1.5, 1e-12);
}

TEST_F(MocapChain, ConvertsNedFrdInputToEnuFlu) {
  cfg.input_frame = InputFrame::Ned;
  MocapProcessor p(cfg);
  RawPose r = raw_at({1.0, 2.0, -3.0}, kT0, 5 * kMs);  // 1 m north, 2 m east, 3 m up
  // Body FRD yawed 90 deg (nose east) in NED: rotation about +z_NED (down) by +90 deg.
  r.q = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()));
  ASSERT_EQ(p.process(r, out), MocapVerdict::Accepted);
  EXPECT_NEAR(out.measured_pos_W_m[0], 2.0, 1e-12);  // east
  EXPECT_NEAR(out.measured_pos_W_m[1], 1.0, 1e-12);  // north
  EXPECT_NEAR(out.measured_pos_W_m[2], 3.0, 1e-12);  // up
  // Nose east in ENU: body x maps to world +x; body up (FLU z) to world +z.
  const Eigen::Matrix3d R = eigq(out.q_WB).toRotationMatrix();
  EXPECT_NEAR((R * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitX()).norm(), 0.0, 1e-12);
  EXPECT_NEAR((R * Eigen::Vector3d::UnitZ() - Eigen::Vector3d::UnitZ()).norm(), 0.0, 1e-12);
  // Body FLU y (left) of a vehicle facing east points north = world +y.
  EXPECT_NEAR((R * Eigen::Vector3d::UnitY() - Eigen::Vector3d::UnitY()).norm(), 0.0, 1e-12);
}

TEST(VelocityKf, ConvergesToAConstantVelocity) {
  VelocityKf kf(8.0, 0.002);
  const Eigen::Vector3d v(1.0, -0.5, 0.25);
  kf.reset({0, 0, 0}, 0);
  for (int i = 1; i <= 100; ++i) {
    const std::int64_t t = i * 10 * kMs;
    ASSERT_TRUE(kf.update(v * (static_cast<double>(t) * 1e-9), t));
  }
  EXPECT_NEAR((kf.vel_W_mps() - v).norm(), 0.0, 1e-3);
  EXPECT_FALSE(kf.update({0, 0, 0}, 10 * kMs)) << "a stamp not after the last one resets";
  EXPECT_EQ(kf.updates(), 0u);
}

TEST_F(MocapChain, LatencyCompensationPredictsAConstantVelocityMotionToTheReceiveInstant) {
  // GIVEN a body moving at a known constant velocity, captured at 100 Hz and received 20 ms later
  const Eigen::Vector3d v(0.8, -0.4, 0.2);
  const Eigen::Vector3d p0(1, 2, 1);
  const std::int64_t latency = 20 * kMs;
  MocapProcessor with(cfg);
  MocapConfig off_cfg = cfg;
  off_cfg.latency_compensation = false;
  MocapProcessor without(off_cfg);
  MocapState a;
  MocapState b;
  for (int i = 0; i < 200; ++i) {
    const std::int64_t t = kT0 + i * 10 * kMs;
    const Eigen::Vector3d pos = p0 + v * (static_cast<double>(t - kT0) * 1e-9);
    ASSERT_EQ(with.process(raw_at(pos, t, latency), a), MocapVerdict::Accepted);
    ASSERT_EQ(without.process(raw_at(pos, t, latency), b), MocapVerdict::Accepted);
  }
  // THEN the compensated position is where the body is at the receive instant
  const Eigen::Vector3d truth_now = p0 + v * (static_cast<double>(a.receive_ns - kT0) * 1e-9);
  EXPECT_EQ(a.valid_at_ns, a.receive_ns);
  EXPECT_LT((eig(a.pos_W_m) - truth_now).norm(), 1e-3);
  // AND without compensation it lags by v * latency
  EXPECT_NEAR((truth_now - eig(b.pos_W_m)).norm(), v.norm() * 0.020, 1e-3);
  EXPECT_EQ(b.valid_at_ns, b.capture_stamp_ns);
}

TEST_F(MocapChain, PredictionHorizonIsCapped) {
  cfg.max_prediction_ms = 10;
  cfg.max_age_ms = 100;
  MocapProcessor p(cfg);
  const Eigen::Vector3d v(1, 0, 0);
  for (int i = 0; i < 100; ++i) {
    const std::int64_t t = kT0 + i * 10 * kMs;
    ASSERT_EQ(feed(p, v * (static_cast<double>(t - kT0) * 1e-9), t, 40 * kMs), MocapVerdict::Accepted);
  }
  EXPECT_EQ(out.valid_at_ns - out.capture_stamp_ns, 10 * kMs);
  EXPECT_NEAR(out.pos_W_m[0] - out.measured_pos_W_m[0], 0.010, 1e-3);
}

TEST(StampMapper, ModesMapCaptureStampsToMonotonic) {
  MocapConfig c;
  c.stamp_mode = StampMode::Synced;
  StampMapper synced(c);
  EXPECT_EQ(synced.capture_mono_ns(raw_at({0, 0, 0}, kT0, 7 * kMs)), kT0);

  c.stamp_mode = StampMode::ReceiveTime;
  c.assumed_latency_ms = 3;
  StampMapper recv(c);
  EXPECT_EQ(recv.capture_mono_ns(raw_at({0, 0, 0}, kT0, 7 * kMs)), kT0 + 4 * kMs);

  // Unsynchronized sender clock (header = capture_mono + 123 s): the minimum of receive -
  // capture over the window recovers the offset, plus the assumed latency.
  c.stamp_mode = StampMode::EstimateOffset;
  c.assumed_latency_ms = 2;
  StampMapper est(c);
  std::int64_t mapped = 0;
  for (int i = 0; i < 50; ++i) {
    const std::int64_t t = kT0 + i * 10 * kMs;
    RawPose r = raw_at({0, 0, 0}, t, (2 + i % 5) * kMs);  // latency 2..6 ms
    r.capture_realtime_ns = t + 123'000'000'000LL;
    mapped = est.capture_mono_ns(r);
    if (i == 49) {
      EXPECT_EQ(mapped, t) << "min latency 2 ms = assumed 2 ms: exact";
    }
  }
}

TEST(RateMonitor, FlagsRatesOutsideTheBand) {
  RateMonitor m(80, 120, 1.0);
  std::int64_t t = kT0;
  for (int i = 0; i < 150; ++i) m.record(t += 10 * kMs);  // 100 Hz
  auto s = m.stats(t);
  EXPECT_TRUE(s.ok);
  EXPECT_NEAR(s.rate_hz, 100.0, 0.5);
  EXPECT_NEAR(s.min_interval_s, 0.010, 1e-9);
  EXPECT_NEAR(s.max_interval_s, 0.010, 1e-9);
  EXPECT_NEAR(s.jitter_s, 0.0, 1e-9);
  bool changed = false;
  for (int i = 0; i < 150; ++i) changed = m.record(t += 14 * kMs) || changed;  // ~71 Hz
  EXPECT_TRUE(changed);
  EXPECT_FALSE(m.ok());
  EXPECT_NEAR(m.stats(t).rate_hz, 71.4, 0.5);
  for (int i = 0; i < 150; ++i) m.record(t += 8 * kMs);  // 125 Hz
  EXPECT_FALSE(m.ok());
  for (int i = 0; i < 150; ++i) m.record(t += 11 * kMs);  // ~91 Hz
  EXPECT_TRUE(m.ok());
  // Silence: the window empties and the rate decays to 0.
  s = m.stats(t + 2'000'000'000LL);
  EXPECT_EQ(s.samples, 0u);
  EXPECT_EQ(s.rate_hz, 0.0);
  EXPECT_FALSE(s.ok);
}

TEST(RateMonitor, ReportsJitterAndExtremes) {
  RateMonitor m(80, 120, 1.0);
  std::int64_t t = kT0;
  for (int i = 0; i < 50; ++i) m.record(t += (i % 2 ? 8 : 12) * kMs);
  const auto s = m.stats(t);
  EXPECT_NEAR(s.min_interval_s, 0.008, 1e-9);
  EXPECT_NEAR(s.max_interval_s, 0.012, 1e-9);
  EXPECT_NEAR(s.jitter_s, 0.002, 1e-6);
}

// One (key, range) table: every key's just-outside value is refused the same way by loading and
// by validate(), and the error names that key.
TEST(MocapConfigKeys, LoadingAndValidateShareOneRangeTable) {
  for (const auto& k : MocapConfig::number_keys()) {
    const double outside = k.range.max + (std::isfinite(k.range.max) ? 1.0 : 0.0);
    MocapConfig c;
    c.*k.field = outside;
    try {
      c.validate();
      ADD_FAILURE() << k.key << " = " << outside << " passed validate()";
    } catch (const lfc::config::KeyError& e) {
      EXPECT_EQ(e.key(), k.key);
    }
    const std::string yaml = "dds:\n  mocap:\n    " + std::string(k.key) + ": " + std::to_string(outside) + "\n";
    try {
      (void)config_from_section(lfc::config::Section::load_string(yaml, "k.yaml").section("dds").section("mocap"));
      ADD_FAILURE() << k.key << " = " << outside << " was loaded";
    } catch (const lfc::config::ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("dds.mocap." + std::string(k.key)), std::string::npos) << e.what();
    }
  }
}

TEST(MocapConfigKeys, ACrossKeyRuleIsReportedAtTheKeyThatBreaksIt) {
  const auto load_error = [](const std::string& body) {
    try {
      (void)config_from_section(
          lfc::config::Section::load_string("dds:\n  mocap:\n" + body, "x.yaml").section("dds").section("mocap"));
    } catch (const lfc::config::ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("(loaded)");
  };
  EXPECT_NE(load_error("    rate_max_hz: 90\n").find("dds.mocap.rate_max_hz: must be at least rate_nominal_hz"),
            std::string::npos)
      << load_error("    rate_max_hz: 90\n");
  EXPECT_NE(load_error("    rate_min_hz: 150\n").find("dds.mocap.rate_min_hz: must be at most rate_nominal_hz"),
            std::string::npos);
  EXPECT_NE(load_error("    rate_window_s: 20\n").find("dds.mocap.rate_window_s"), std::string::npos);
  // The range validate() used to allow, (0, 1), and the loader did not, [0.001, 0.9], is one now.
  MocapConfig c;
  c.max_quat_norm_error = 0.95;
  EXPECT_THROW(c.validate(), lfc::config::KeyError);
}

}  // namespace
}  // namespace lfc::mocap
