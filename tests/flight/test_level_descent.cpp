#include "lfc/flight/level_descent.hpp"

#include <gtest/gtest.h>

#include "../common/key_table.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace lfc::flight {
namespace {

// GIVEN a vertical point mass whose true hover thrust equals the estimate
// WHEN it descends blind from 1.2 m starting at rest
// THEN it sinks at the target speed and touches down well below 0.5 m/s.
TEST(LevelDescent, TouchdownBelowHalfMetrePerSecond) {
  LevelDescent::Config c;
  LevelDescent d(c);
  const double hover_N = c.mass_kg * 9.81;
  d.start(0.0, hover_N);
  double z = 1.2, vz = 0.0;
  const double dt = 0.0025;
  for (int i = 0; i < 40000 && z > 0.0; ++i) {
    const double thrust = d.step(dt);
    vz += (thrust / c.mass_kg - 9.81) * dt;
    z += vz * dt;
  }
  EXPECT_LE(z, 0.0);
  EXPECT_LT(std::abs(vz), 0.5);
  EXPECT_NEAR(vz, -c.descent_speed_mps, 0.02);
}

// GIVEN a vertical point mass with air drag (the vehicle's k) and the same k in the model
// WHEN it descends blind from 1.2 m
// THEN the real sink rate holds the target (it does not decay under drag), so the vehicle is on
// the ground by the model's time-to-ground (1.2 m / 0.3 m/s = 4 s, plus the 0.5 s to get going).
TEST(LevelDescent, DragInTheModelKeepsTheRealSinkRateOnTarget) {
  LevelDescent::Config c;
  c.linear_drag_N_per_mps = 0.03;
  LevelDescent d(c);
  const double hover_N = c.mass_kg * 9.81;
  d.start(0.0, hover_N);
  double z = 1.2, vz = 0.0, t = 0.0;
  const double dt = 0.0025;
  for (; t < 4.5 && z > 0.0; t += dt) {
    const double thrust = d.step(dt);
    vz += ((thrust - c.linear_drag_N_per_mps * vz) / c.mass_kg - 9.81) * dt;
    z += vz * dt;
  }
  EXPECT_LE(z, 0.0) << "still " << z << " m up after " << t << " s";
  EXPECT_NEAR(vz, -c.descent_speed_mps, 0.02);
  EXPECT_NEAR(d.estimated_vel_z_W_mps(), vz, 0.01);
}

TEST(LevelDescent, ThrustStaysWithinTheRatioBand) {
  LevelDescent::Config c;
  LevelDescent d(c);
  d.start(3.0, 2.0);  // climbing fast: wants much less thrust
  EXPECT_DOUBLE_EQ(d.step(0.01), c.min_thrust_ratio * 2.0);
  d.start(-3.0, 2.0);  // falling fast: wants much more
  EXPECT_DOUBLE_EQ(d.step(0.01), c.max_thrust_ratio * 2.0);
}

TEST(LevelDescent, BrokenHoverEstimateFallsBackToWeight) {
  LevelDescent::Config c;
  LevelDescent d(c);
  d.start(std::numeric_limits<double>::quiet_NaN(), -1.0);
  EXPECT_DOUBLE_EQ(d.hover_thrust_N(), c.mass_kg * 9.81);
  EXPECT_DOUBLE_EQ(d.estimated_vel_z_W_mps(), 0.0);
  const double t = d.step(std::numeric_limits<double>::quiet_NaN());
  EXPECT_TRUE(std::isfinite(t));
}

// The constructor checks the table lfcd's loader reads blind_descent through.
TEST(LevelDescent, RefusesEachTableKeyOutsideItsRange) {
  test::expect_validation_refuses_each_key(
      LevelDescent::Config::number_keys(), LevelDescent::Config{}, [](const LevelDescent::Config& c) { LevelDescent d(c); },
      "LevelDescent::Config.");
}

TEST(LevelDescent, RejectsBadConfig) {
  LevelDescent::Config c;
  c.mass_kg = 0.0;
  try {
    LevelDescent d(c);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "LevelDescent::Config.mass_kg: must be > 0");
  }
}

}  // namespace
}  // namespace lfc::flight
