// Virtual leader trajectories, obstacle geometry and the LFC generator: signs of the field, zero
// field far away, continuity of V_ob (across the centre and the line of approach), the
// tie-break, convergence to the leader, NaN rejection, capacity, no allocation in step().

#include "lfc/guidance/lfc_generator.hpp"
#include "lfc/guidance/obstacle.hpp"
#include "lfc/guidance/trajectory.hpp"

#include <gtest/gtest.h>

#include "../model/error_of.hpp"

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <limits>
#include <new>
#include <vector>

// Counts heap allocations while armed (the step functions must make none).
namespace {
std::atomic<bool> g_count_allocations{false};
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t n) {
  if (g_count_allocations.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace {

using lfc::Status;
using namespace lfc::guidance;

const double kNan = std::numeric_limits<double>::quiet_NaN();

using lfc::test::error_of;

LfcConfig default_lfc() {
  const auto s = lfc::config::Section::load_file(std::string(LFC_SOURCE_DIR) + "/config/gains/default.yaml");
  return LfcConfig::from_section(s.section("lfc"));
}

ObstacleState column(const Eigen::Vector3d& pos, const Eigen::Vector3d& vel = Eigen::Vector3d::Zero()) {
  ObstacleState o;
  o.pos_W_m = pos;
  o.vel_W_mps = vel;
  o.radius_m = 0.35;
  o.zone_radius_m = 0.75;
  return o;
}

TrajectorySample at_rest(const Eigen::Vector3d& p) {
  TrajectorySample s;
  s.pos_W_m = p;
  return s;
}

// ---- trajectories

void expect_derivatives_consistent(const Trajectory& tr, double t0, double t1) {
  const double h = 1e-4;
  for (double t = t0; t < t1; t += 0.37) {
    const auto a = tr.sample(t - h);
    const auto b = tr.sample(t + h);
    const auto m = tr.sample(t);
    EXPECT_LT(((b.pos_W_m - a.pos_W_m) / (2 * h) - m.vel_W_mps).norm(), 1e-5) << "t = " << t;
    EXPECT_LT(((b.vel_W_mps - a.vel_W_mps) / (2 * h) - m.acc_W_mps2).norm(), 1e-4) << "t = " << t;
  }
}

TEST(Trajectory, CircleGeometryAndDerivatives) {
  const Trajectory c = Trajectory::circle({0, 0, 1.5}, 1.75, 0.03, 0.0);
  EXPECT_LT((c.sample(0).pos_W_m - Eigen::Vector3d(1.75, 0, 1.5)).norm(), 1e-12);
  EXPECT_NEAR(c.sample(10).vel_W_mps.norm(), 1.75 * 0.03, 1e-12);
  EXPECT_NEAR((c.sample(33).pos_W_m - Eigen::Vector3d(0, 0, 1.5)).norm(), 1.75, 1e-12);
  expect_derivatives_consistent(c, 0.1, 20);
}

TEST(Trajectory, LemniscateAndHover) {
  const Trajectory l = Trajectory::lemniscate({1, 0, 1}, 2.0, 0.3, 0.2);
  expect_derivatives_consistent(l, 0.1, 20);
  const Trajectory h = Trajectory::hover({1, 2, 3});
  EXPECT_EQ(h.sample(5).pos_W_m, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(h.sample(5).vel_W_mps, Eigen::Vector3d::Zero());
}

TEST(Trajectory, WaypointsPassThroughPointsWithContinuousVelocity) {
  const WaypointPath path({{0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1.5}}, 0.5);
  const Trajectory w = Trajectory::waypoints(path);
  EXPECT_LT((w.sample(0).pos_W_m - Eigen::Vector3d(0, 0, 1)).norm(), 1e-12);
  EXPECT_LT((w.sample(2.0).pos_W_m - Eigen::Vector3d(1, 0, 1)).norm(), 1e-12);
  EXPECT_LT((w.sample(100).pos_W_m - Eigen::Vector3d(0, 1, 1.5)).norm(), 1e-12);
  EXPECT_EQ(w.sample(0).vel_W_mps, Eigen::Vector3d::Zero());
  // Velocity is continuous across each waypoint.
  for (double tk : {2.0, 4.0}) {
    EXPECT_LT((w.sample(tk - 1e-7).vel_W_mps - w.sample(tk + 1e-7).vel_W_mps).norm(), 1e-5);
  }
  expect_derivatives_consistent(w, 0.1, 1.9);
}

TEST(Trajectory, BadYamlNamesKeyAndReason) {
  const auto s = lfc::config::Section::load_string("type: spiral\n", "r.yaml");
  EXPECT_EQ(error_of([&] { (void)Trajectory::from_section(s); }),
            "r.yaml:1: type: 'spiral' is not one of: hover, circle, lemniscate, waypoints");
  const auto r = lfc::config::Section::load_string("type: circle\ncenter_m: [0, 0, 1]\nradius_m: 0\nrate_radps: 1\n", "r.yaml");
  EXPECT_EQ(error_of([&] { (void)Trajectory::from_section(r); }), "r.yaml:3: radius_m: 0 is out of range [0.01, 100]");
}

// ---- obstacles

TEST(Obstacle, ClearanceOfCylinderAndSphere) {
  ObstacleState c = column({0, 0, 1});
  c.half_height_m = 1.0;
  EXPECT_NEAR(c.clearance_m({1.0, 0, 1}), 0.65, 1e-12);
  EXPECT_NEAR(c.clearance_m({0, 0, 2.5}), 0.5, 1e-12);   // above the cap
  EXPECT_NEAR(c.clearance_m({0.1, 0, 1}), -0.25, 1e-12);  // inside
  EXPECT_TRUE(c.zone_contains({0.74, 0, 1}));
  EXPECT_FALSE(c.zone_contains({0.76, 0, 1}));
  ObstacleState s = column({0, 0, 1});
  s.shape = Shape::sphere;
  EXPECT_NEAR(s.clearance_m({0, 0.6, 1.8}), 1.0 - 0.35, 1e-12);
}

TEST(Obstacle, MotionModels) {
  const Obstacle moving(column({1.75, 1.5, 1.5}, {-0.1, 0, 0}));
  EXPECT_LT((moving.sample(10).pos_W_m - Eigen::Vector3d(0.75, 1.5, 1.5)).norm(), 1e-12);
  const auto s = lfc::config::Section::load_string(
      "waypoints: {points: [{position_m: [0, 0, 1]}, {position_m: [2, 0, 1]}], speed_mps: 1}\nradius_m: 0.2\n"
      "zone_radius_m: 0.5\n",
      "o.yaml");
  const Obstacle w = Obstacle::from_section(s);
  EXPECT_LT((w.sample(2.0).pos_W_m - Eigen::Vector3d(2, 0, 1)).norm(), 1e-12);
}

TEST(Obstacle, BadYamlNamesKeyAndReason) {
  const auto zone = lfc::config::Section::load_string("position_m: [0, 0, 1]\nradius_m: 0.5\nzone_radius_m: 0.4\n", "o.yaml");
  EXPECT_EQ(error_of([&] { (void)Obstacle::from_section(zone); }),
            "o.yaml:3: zone_radius_m: must be larger than radius_m (0.500000)");
  const auto both = lfc::config::Section::load_string(
      "position_m: [0, 0, 1]\nradius_m: 0.2\nzone_radius_m: 0.4\nwaypoints: {points: [], speed_mps: 1}\n", "o.yaml");
  EXPECT_EQ(error_of([&] { (void)Obstacle::from_section(both); }),
            "o.yaml:1: position_m: give either position_m (with velocity_mps) or waypoints");
  const auto typo = lfc::config::Section::load_string("position_m: [0, 0, 1]\nradius_m: 0.2\nzone_radius_m: 0.4\nspeed: 1\n", "o.yaml");
  EXPECT_EQ(error_of([&] { (void)Obstacle::from_section(typo); }), "o.yaml:4: speed: unknown key");
}

// ---- the field V_ob

TEST(Field, PointsAwayFromTheObstacle) {
  const LfcGenerator g(default_lfc());
  const ObstacleState o = column({0, 0, 1});
  const TrajectorySample leader = at_rest({0, 0, 1});
  for (double ang = 0.0; ang < 6.28; ang += 0.3) {
    const Eigen::Vector3d p(0.6 * std::cos(ang), 0.6 * std::sin(ang), 1.0);
    const ObstacleState obs[1] = {o};
    const Eigen::Vector3d v = g.field(p, leader, obs);
    EXPECT_GT(v.dot(p - o.pos_W_m), 0.0) << "angle " << ang;
    EXPECT_NEAR(v.z(), 0.0, 1e-12);  // a_z = 0 by default, and beside a column the field is horizontal
  }
}

TEST(Field, IsExactlyZeroFarAway) {
  const LfcConfig c = default_lfc();
  const LfcGenerator g(c);
  const ObstacleState obs[1] = {column({0, 0, 1}, {0.3, 0, 0})};
  // Beyond cutoff_sigmas standard deviations from the surface.
  const double sigma = (0.75 - 0.35) / c.zone_sigmas;
  const double far = 0.35 + c.cutoff_sigmas * sigma + 1e-9;
  EXPECT_EQ(g.field({far, 0, 1}, at_rest({0, 0, 1}), obs), Eigen::Vector3d::Zero());
  EXPECT_EQ(g.field({10, 10, 1}, at_rest({0, 0, 1}), obs), Eigen::Vector3d::Zero());
  EXPECT_NE(g.field({far - 0.05, 0, 1}, at_rest({0, 0, 1}), obs), Eigen::Vector3d::Zero());
}

TEST(Field, IsContinuousAcrossTheCentreAndTheLineOfApproach) {
  // An obstacle approaching along -x toward a hover point: the line of approach is y = 0 and the
  // radial field is degenerate on it and at the centre. Walk p across both on a fine grid and
  // bound the jump between neighbours.
  const LfcGenerator g(default_lfc());
  const ObstacleState obs[1] = {column({0, 0, 1}, {-0.5, 0, 0})};
  const TrajectorySample leader = at_rest({-1, 0, 1});
  const double h = 1e-3;
  double max_jump = 0.0;
  for (double x = -0.8; x <= 0.8; x += 0.02) {
    for (double y = -0.05; y <= 0.05; y += h) {
      const Eigen::Vector3d a = g.field({x, y, 1}, leader, obs);
      const Eigen::Vector3d b = g.field({x, y + h, 1}, leader, obs);
      const Eigen::Vector3d c = g.field({x + h, y, 1}, leader, obs);
      ASSERT_TRUE(a.allFinite());
      max_jump = std::max({max_jump, (b - a).norm(), (c - a).norm()});
    }
  }
  // Lipschitz bound of the law: |a| (1/core + lateral_gain/lateral_ramp) = 6 x (20 + 7.5) = 165 per metre.
  EXPECT_LT(max_jump, 200.0 * h);
}

TEST(Field, TieBreakAtTheCentreAndOnTheLineOfApproach) {
  const LfcGenerator g(default_lfc());
  // Obstacle moving -x: approach direction w = -x, lateral l = z x w = -y.
  const ObstacleState obs[1] = {column({0, 0, 1}, {-0.5, 0, 0})};
  const TrajectorySample leader = at_rest({-1, 0, 1});
  const Eigen::Vector3d at_centre = g.field({0, 0, 1}, leader, obs);
  EXPECT_GT(at_centre.norm(), 0.5);  // well defined, not zero
  EXPECT_LT(at_centre.y(), 0.0);     // the documented side: +l = -y
  const Eigen::Vector3d on_line = g.field({-0.6, 0, 1}, leader, obs);
  EXPECT_LT(on_line.x(), 0.0);  // pushed ahead of the obstacle
  EXPECT_LT(on_line.y(), 0.0);  // and sideways, to the tie-break side
  // Off the line the vehicle keeps its own side.
  EXPECT_GT(g.field({-0.6, 0.1, 1}, leader, obs).y(), 0.0);
}

TEST(Field, StaticObstacleAndStaticLeaderStillHaveADirection) {
  const LfcGenerator g(default_lfc());
  const ObstacleState obs[1] = {column({0, 0, 1})};
  const Eigen::Vector3d v = g.field({0, 0, 1}, at_rest({0, 0, 1}), obs);  // everything coincides
  EXPECT_GT(v.norm(), 0.5);
  EXPECT_TRUE(v.allFinite());
}

// ---- the generator

TEST(LfcGenerator, ConvergesToTheLeaderWithoutObstacles) {
  // GIVEN the reference starting 1 m away from a circling leader, and a vehicle that follows r
  // exactly, THEN r converges to the leader and moves with it.
  LfcGenerator g(default_lfc());
  const Trajectory c = Trajectory::circle({0, 0, 1.5}, 1.75, 0.03, 0.0);
  g.reset({0.75, 0, 1.5});
  VehicleSample v{{0.75, 0, 1.5}, Eigen::Vector3d::Zero()};
  double t = 0;
  for (int k = 0; k < 2000; ++k, t += 0.01) {
    ASSERT_EQ(g.step(c.sample(t), v, {}, 0.01), Status::ok);
    v = {g.output().pos_W_m, g.output().vel_W_mps};
  }
  EXPECT_LT((g.output().pos_W_m - c.sample(t).pos_W_m).norm(), 1e-3);
  EXPECT_LT((g.output().vel_W_mps - c.sample(t).vel_W_mps).norm(), 1e-3);
}

TEST(LfcGenerator, SignsOfEachTerm) {
  LfcConfig base = default_lfc();
  base.k_s.setZero();
  base.k_cl.setZero();
  base.k_ob.setZero();
  base.k_p.setZero();
  base.k_d.setZero();
  const TrajectorySample leader = at_rest({1, 0, 0});
  const VehicleSample vehicle{{0, 1, 0}, Eigen::Vector3d::Zero()};
  auto rate = [&](const std::function<void(LfcConfig&)>& set) {
    LfcConfig c = base;
    set(c);
    LfcGenerator g(c);
    g.reset(Eigen::Vector3d::Zero());
    EXPECT_EQ(g.step(leader, vehicle, {}, 0.01), Status::ok);
    return g.output().vel_W_mps;
  };
  EXPECT_GT(rate([](LfcConfig& c) { c.k_cl.setOnes(); }).x(), 0.0);  // K_CL: toward the leader
  EXPECT_GT(rate([](LfcConfig& c) { c.k_p.setOnes(); }).y(), 0.0);   // K_P: toward the vehicle
  EXPECT_EQ(rate([](LfcConfig&) {}), Eigen::Vector3d::Zero());
}

TEST(LfcGenerator, ObstacleMovesTheReferenceAwayAndSpeedIsSaturated) {
  LfcConfig c = default_lfc();
  c.max_ref_speed_mps = 0.5;
  LfcGenerator g(c);
  g.reset({0, 0, 1});
  const ObstacleState obs[1] = {column({0.5, 0.05, 1})};
  ASSERT_EQ(g.step(at_rest({0, 0, 1}), {{0, 0, 1}, Eigen::Vector3d::Zero()}, obs, 0.01), Status::ok);
  EXPECT_LT(g.output().vel_W_mps.x(), 0.0);
  EXPECT_NEAR(g.output().vel_W_mps.norm(), 0.5, 1e-12);
  EXPECT_GT(g.state().max_field, 0.0);
  EXPECT_EQ(g.state().active_obstacles, 1u);
}

TEST(LfcGenerator, NanInputsAreRejectedAndOutputHeld) {
  LfcGenerator g(default_lfc());
  g.reset({0, 0, 1});
  const TrajectorySample leader = at_rest({0.1, 0, 1});
  const VehicleSample vs{{0, 0, 1}, Eigen::Vector3d::Zero()};
  ASSERT_EQ(g.step(leader, vs, {}, 0.01), Status::ok);
  const LfcOutput before = g.output();
  TrajectorySample bad_leader = leader;
  bad_leader.vel_W_mps.y() = kNan;
  EXPECT_EQ(g.step(bad_leader, vs, {}, 0.01), Status::nonfinite_input);
  VehicleSample bad_vehicle = vs;
  bad_vehicle.pos_W_m.z() = std::numeric_limits<double>::infinity();
  EXPECT_EQ(g.step(leader, bad_vehicle, {}, 0.01), Status::nonfinite_input);
  ObstacleState bad_obs = column({1, 0, 1});
  bad_obs.vel_W_mps.x() = kNan;
  const ObstacleState obs[1] = {bad_obs};
  EXPECT_EQ(g.step(leader, vs, obs, 0.01), Status::nonfinite_input);
  EXPECT_EQ(g.step(leader, vs, {}, 0.0), Status::bad_dt);
  EXPECT_EQ(g.output().pos_W_m, before.pos_W_m);
  EXPECT_EQ(g.output().vel_W_mps, before.vel_W_mps);
}

TEST(LfcGenerator, StepMakesNoAllocationWithAThousandObstacles) {
  LfcGenerator g(default_lfc());
  std::vector<ObstacleState> obs;
  for (int i = 0; i < 1000; ++i) obs.push_back(column({0.3 * (i % 40) - 6, 0.3 * (i / 40) - 4, 1}, {0.1, 0, 0}));
  g.reset({0, 0, 1});
  g_allocations = 0;
  g_count_allocations = true;
  Status s = Status::ok;
  for (int k = 0; k < 10; ++k) s = g.step(at_rest({0, 0, 1}), {{0, 0, 1}, Eigen::Vector3d::Zero()}, obs, 0.01);
  g_count_allocations = false;
  EXPECT_EQ(s, Status::ok);
  EXPECT_EQ(g_allocations.load(), 0);
  EXPECT_EQ(g.field_strengths().size(), 1000u);
}

TEST(LfcGenerator, ObstaclesBeyondCapacityAreCounted) {
  LfcConfig c = default_lfc();
  c.max_obstacles = 2;
  LfcGenerator g(c);
  const std::vector<ObstacleState> obs(5, column({5, 5, 1}));
  ASSERT_EQ(g.step(at_rest({0, 0, 1}), {{0, 0, 1}, Eigen::Vector3d::Zero()}, obs, 0.01), Status::ok);
  EXPECT_EQ(g.state().obstacles_ignored, 3u);
}

TEST(LfcConfig, BadValueNamesKeyAndRange) {
  const auto s = lfc::config::Section::load_string("k_ob: [1, 1, -2]\n", "g.yaml");
  EXPECT_EQ(error_of([&] { (void)LfcConfig::from_section(s); }), "g.yaml:1: k_ob: z = -2 is out of range [0, 100]");
  const auto u = lfc::config::Section::load_string("k_obs: [1, 1, 1]\n", "g.yaml");
  EXPECT_EQ(error_of([&] { (void)LfcConfig::from_section(u); }), "g.yaml:1: k_obs: unknown key");
  LfcConfig c;
  c.zone_sigmas = 0.1;
  EXPECT_EQ(error_of([&] { LfcGenerator g(c); }), "lfc: zone_sigmas: 0.1 is out of range [0.5, 10]");
}

// The edge from lfc's obstacle value (as rt/lfc/obstacles delivers it): a sphere must arrive
// valid (lfcd once gave it a half height of 0, which valid() refuses, and so flew every sphere
// from DDS as if it were not there), a cylinder with half its height.
TEST(ObstacleEdge, SpheresAndCylindersFromTheValueFormAreValid) {
  lfc::Obstacle v;
  v.pos_W_m = {1.0, 0.0, 1.0};
  v.shape = lfc::ObstacleShape::Sphere;
  v.radius_m = 0.2;
  v.detection_radius_m = 0.6;
  const ObstacleState sphere = ObstacleState::from(v);
  EXPECT_TRUE(sphere.valid());
  EXPECT_EQ(sphere.shape, Shape::sphere);
  EXPECT_NEAR(sphere.clearance_m(Eigen::Vector3d(1.0, 0.0, 2.0)), 0.8, 1e-12) << "above a sphere: spherical distance";
  v.shape = lfc::ObstacleShape::Cylinder;
  v.height_m = 2.0;
  const ObstacleState cyl = ObstacleState::from(v);
  EXPECT_TRUE(cyl.valid());
  EXPECT_EQ(cyl.shape, Shape::cylinder);
  EXPECT_DOUBLE_EQ(cyl.half_height_m, 1.0);
  EXPECT_DOUBLE_EQ(cyl.zone_radius_m, 0.6);
}

}  // namespace
