// Virtual leader trajectories, obstacle geometry and the LFC generator: signs of the field, zero
// field far away, continuity of V_ob (across the centre and the line of approach), the
// tie-break, convergence to the leader, NaN rejection, capacity, no allocation in step().

#include "lfc/guidance/lfc_generator.hpp"
#include "lfc/guidance/obstacle.hpp"
#include "lfc/guidance/trajectory.hpp"

#include <gtest/gtest.h>

#include "../common/key_table.hpp"
#include "../model/error_of.hpp"
#include "source_dir.hpp"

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
const double kBody = 0.28;  // the AR.Drone's body radius: keep-out 0.38 m with the default margin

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

TEST(Obstacle, OutwardNormalOfEachRegion) {
  ObstacleState c = column({0, 0, 1});
  c.half_height_m = 1.0;  // from z = 0 to z = 2
  EXPECT_LT((c.outward_normal({1.0, 0, 1}) - Eigen::Vector3d(1, 0, 0)).norm(), 1e-12);   // beside the wall
  EXPECT_LT((c.outward_normal({0.1, 0, 2.5}) - Eigen::Vector3d(0, 0, 1)).norm(), 1e-12);  // above the cap
  EXPECT_LT((c.outward_normal({0.1, 0, -0.5}) - Eigen::Vector3d(0, 0, -1)).norm(), 1e-12);  // below
  EXPECT_LT((c.outward_normal({0.35 + 0.3, 0, 2.4}) - Eigen::Vector3d(0.6, 0, 0.8)).norm(), 1e-12);  // the rim
  EXPECT_LT((c.outward_normal({0.3, 0, 1.0}) - Eigen::Vector3d(1, 0, 0)).norm(), 1e-12);  // inside: nearest wall
  EXPECT_LT((c.outward_normal({0.0, 0.1, 1.95}) - Eigen::Vector3d(0, 0, 1)).norm(), 1e-12);  // inside: nearest cap
  EXPECT_EQ(c.outward_normal({0, 0, 1}), Eigen::Vector3d::Zero());  // on the axis, mid-height: undefined
  ObstacleState s = column({0, 0, 1});
  s.shape = Shape::sphere;
  EXPECT_LT((s.outward_normal({0, 0.3, 1.4}) - Eigen::Vector3d(0, 0.6, 0.8)).norm(), 1e-12);
  EXPECT_EQ(s.outward_normal({0, 0, 1}), Eigen::Vector3d::Zero());
}

TEST(Obstacle, ValidityOfShapesGainsAndExtents) {
  ObstacleState s = column({0, 0, 1});
  s.shape = Shape::sphere;
  s.half_height_m = 0.0;  // unused for a sphere: no reason to refuse it
  EXPECT_TRUE(s.valid());
  ObstacleState c = column({0, 0, 1});
  c.half_height_m = 0.0;
  EXPECT_FALSE(c.valid()) << "a cylinder of no height";
  c.half_height_m = 1.0;
  c.gain_mps = {1, 1, -1};
  EXPECT_FALSE(c.valid()) << "a negative zone gain";
  c.gain_mps = {1, 1, 1};
  c.extent_m = {0.2, 0.0, 0.2};
  EXPECT_FALSE(c.valid()) << "an extent of zero on one axis only";
  c.extent_m = {0.2, 0.2, 0.2};
  EXPECT_TRUE(c.valid());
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
  const LfcGenerator g(default_lfc(), kBody);
  const ObstacleState o = column({0, 0, 1});
  const TrajectorySample leader = at_rest({0, 0, 1});
  for (double ang = 0.0; ang < 6.28; ang += 0.3) {
    const Eigen::Vector3d p(0.6 * std::cos(ang), 0.6 * std::sin(ang), 1.0);
    const ObstacleState obs[1] = {o};
    const Eigen::Vector3d v = g.field(p, leader, obs);
    EXPECT_GT(v.dot(p - o.pos_W_m), 0.0) << "angle " << ang;
    EXPECT_NEAR(v.z(), 0.0, 1e-12);  // beside an unbounded column the field is horizontal
  }
}

TEST(Field, IsExactlyZeroFarAway) {
  const LfcConfig c = default_lfc();
  const LfcGenerator g(c, kBody);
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
  const LfcGenerator g(default_lfc(), kBody);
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
  const LfcGenerator g(default_lfc(), kBody);
  // Obstacle moving -x toward a hovering leader: approach direction w = -x, lateral l = z x w =
  // -y, turned to the preferred side, which for a hovering leader is +y.
  const ObstacleState obs[1] = {column({0, 0, 1}, {-0.5, 0, 0})};
  const TrajectorySample leader = at_rest({-1, 0, 1});
  const Eigen::Vector3d at_centre = g.field({0, 0, 1}, leader, obs);
  EXPECT_GT(at_centre.norm(), 0.5);  // well defined, not zero
  EXPECT_GT(at_centre.y(), 0.0);     // the documented side: +y for a hovering leader
  const Eigen::Vector3d on_line = g.field({-0.6, 0, 1}, leader, obs);
  EXPECT_LT(on_line.x(), 0.0);  // pushed ahead of the obstacle
  EXPECT_GT(on_line.y(), 0.0);  // and sideways, to the tie-break side
  // Off the line the vehicle keeps its own side, on either side.
  EXPECT_GT(g.field({-0.6, 0.1, 1}, leader, obs).y(), 0.0);
  EXPECT_LT(g.field({-0.6, -0.1, 1}, leader, obs).y(), 0.0);
  // A moving leader prefers its left: leader flying +x, the tie goes to +y; flying -x, to -y.
  TrajectorySample east = leader;
  east.vel_W_mps = {0.3, 0, 0};
  TrajectorySample west = leader;
  west.vel_W_mps = {-0.3, 0, 0};
  const ObstacleState still[1] = {column({0, 0, 1})};
  EXPECT_GT(g.field({-0.6, 0, 1}, east, still).y(), 0.0);
  EXPECT_LT(g.field({0.6, 0, 1}, west, still).y(), 0.0);
}

TEST(Field, SymmetricObstaclesAgreeOnOneSideInsteadOfCancelling) {
  // Two columns converging from +x and -x on a hovering leader: per obstacle, their tie-breaks
  // pointed to opposite sides and the field was exactly zero between them. Decided together,
  // both push to the same side.
  const LfcGenerator g(default_lfc(), kBody);
  const ObstacleState obs[2] = {column({-0.7, 0, 1}, {0.1, 0, 0}), column({0.7, 0, 1}, {-0.1, 0, 0})};
  const Eigen::Vector3d v = g.field({0, 0, 1}, at_rest({0, 0, 1}), obs);
  EXPECT_NEAR(v.x(), 0.0, 1e-12);  // the radial parts still cancel, by symmetry
  EXPECT_GT(v.y(), 0.2);            // but the lateral part does not: out of the pinch, to +y
  // Mirrored the same way, in the same order or the other: the answer is the same.
  const ObstacleState swapped[2] = {obs[1], obs[0]};
  EXPECT_LT((g.field({0, 0, 1}, at_rest({0, 0, 1}), swapped) - v).norm(), 1e-12);
}

TEST(Field, VerticalAvoidanceAboveAndBelow) {
  // a_z is on by default: a sphere above the path pushes down, a table below pushes up.
  const LfcGenerator g(default_lfc(), kBody);
  ObstacleState ball = column({0, 0, 2.0});
  ball.shape = Shape::sphere;
  ball.radius_m = 0.2;
  ball.zone_radius_m = 0.8;
  const ObstacleState above[1] = {ball};
  EXPECT_LT(g.field({0, 0, 1.5}, at_rest({0, 0, 1.5}), above).z(), -0.5);
  ObstacleState table = column({0, 0, 0.5});
  table.radius_m = 0.6;
  table.zone_radius_m = 1.0;
  table.half_height_m = 0.5;  // top at 1.0 m
  const ObstacleState below[1] = {table};
  const Eigen::Vector3d up = g.field({0.1, 0, 1.3}, at_rest({0.1, 0, 1.3}), below);
  EXPECT_GT(up.z(), 0.5);
}

TEST(Field, PerObstacleGainAndExtentAreUsed) {
  const LfcGenerator g(default_lfc(), kBody);
  ObstacleState o = column({0, 0, 1});
  const ObstacleState plain[1] = {o};
  const Eigen::Vector3d p(0.55, 0.0, 1.0);
  const double v_default = g.field(p, at_rest({0, 0, 1}), plain).x();
  o.gain_mps = {1.0, 1.0, 1.0};
  const ObstacleState weak[1] = {o};
  EXPECT_NEAR(g.field(p, at_rest({0, 0, 1}), weak).x(), v_default / 6.0, 1e-9);  // a 6 -> 1 m/s
  o.gain_mps.setZero();
  o.extent_m = {0.02, 0.02, 0.02};  // a narrow zone: nothing left 0.2 m from the surface
  const ObstacleState narrow[1] = {o};
  EXPECT_EQ(g.field(p, at_rest({0, 0, 1}), narrow), Eigen::Vector3d::Zero());
}

TEST(Field, StaticObstacleAndStaticLeaderGiveARadialField) {
  // Nothing moves relative to the leader: no passing side, the field points straight away (so
  // a reference held off by it rests instead of circling the obstacle).
  const LfcGenerator g(default_lfc(), kBody);
  const ObstacleState obs[1] = {column({0, 0, 1})};
  const Eigen::Vector3d v = g.field({0.5, 0.2, 1}, at_rest({0.3, 0.1, 1}), obs);
  EXPECT_GT(v.norm(), 0.5);
  EXPECT_NEAR(v.normalized().dot(Eigen::Vector3d(0.5, 0.2, 0).normalized()), 1.0, 1e-12);
}

TEST(LfcGenerator, AReferenceOnAStaticObstacleStillHasAWayOut) {
  // Everything coincides (reference, leader and obstacle centre): the field has no direction
  // there, the keep-out barrier does (the preferred side, +y for a hovering leader).
  LfcGenerator g(default_lfc(), kBody);
  g.reset({0, 0, 1});
  const ObstacleState obs[1] = {column({0, 0, 1})};
  ASSERT_EQ(g.step(at_rest({0, 0, 1}), {{0, 0, 1}, Eigen::Vector3d::Zero()}, obs, 0.01), Status::ok);
  EXPECT_EQ(g.state().barrier_active, 1u);
  for (int k = 0; k < 19; ++k) {  // 0.2 s: the rate has had time to build up (max_ref_accel_mps2 5)
    ASSERT_EQ(g.step(at_rest({0, 0, 1}), {g.output().pos_W_m, g.output().vel_W_mps}, obs, 0.01), Status::ok);
  }
  EXPECT_TRUE(g.output().vel_W_mps.allFinite());
  EXPECT_GT(g.output().vel_W_mps.y(), 0.5);
}

// ---- the generator

TEST(LfcGenerator, ConvergesToTheLeaderWithoutObstacles) {
  // GIVEN the reference starting 1 m away from a circling leader, and a vehicle that follows r
  // exactly, THEN r converges to the leader and moves with it.
  LfcGenerator g(default_lfc(), kBody);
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
    LfcGenerator g(c, kBody);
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
  LfcGenerator g(c, kBody);
  g.reset({0, 0, 1});
  const ObstacleState obs[1] = {column({0.5, 0.05, 1})};
  for (int k = 0; k < 20; ++k) {  // 0.2 s: enough for the rate to reach 0.5 m/s at 5 m/s^2
    ASSERT_EQ(g.step(at_rest({0, 0, 1}), {g.output().pos_W_m, g.output().vel_W_mps}, obs, 0.01), Status::ok);
  }
  EXPECT_LT(g.output().vel_W_mps.x(), 0.0);
  EXPECT_NEAR(g.output().vel_W_mps.norm(), 0.5, 1e-12);
  EXPECT_GT(g.state().max_field, 0.0);
  EXPECT_EQ(g.state().active_obstacles, 1u);
}

TEST(LfcGenerator, TheRateChangesNoFasterThanTheAccelerationLimitAndIsFedForward) {
  // GIVEN a reference at rest on a leader that moves at 1 m/s from the start, THEN the rate
  // starts at zero (engaging is bumpless), grows by at most max_ref_accel_mps2 * dt per step, and
  // the acceleration fed forward converges on that of the rate.
  const LfcConfig c = default_lfc();
  LfcGenerator g(c, kBody);
  g.reset({0, 0, 1});
  Eigen::Vector3d before = Eigen::Vector3d::Zero();
  TrajectorySample leader = at_rest({0, 0, 1});
  leader.vel_W_mps = {1, 0, 0};
  constexpr int kSteps = 15;  // 0.15 s: 0.75 m/s at 5 m/s^2, short of the 1 m/s the law asks for
  for (int k = 0; k < kSteps; ++k) {
    leader.pos_W_m.x() = 0.01 * k;
    ASSERT_EQ(g.step(leader, {g.output().pos_W_m, g.output().vel_W_mps}, {}, 0.01), Status::ok);
    const Eigen::Vector3d now = g.output().vel_W_mps;
    EXPECT_LE((now - before).norm(), c.max_ref_accel_mps2 * 0.01 + 1e-12) << "step " << k;
    before = now;
  }
  EXPECT_NEAR(g.output().vel_W_mps.x(), kSteps * c.max_ref_accel_mps2 * 0.01, 1e-9) << "limited all along";
  EXPECT_NEAR(g.output().acc_W_mps2.x(), c.max_ref_accel_mps2, 0.1 * c.max_ref_accel_mps2);
  EXPECT_LT(g.output().acc_W_mps2.tail<2>().norm(), 1e-9);
}

// Flies the generator alone for `seconds` at 100 Hz, the vehicle following the reference exactly
// (the position loop's part is the scenario tests'). Obstacles and the leader are functions of t.
struct Flight {
  double min_keep_out_clearance_m = 1e9;  // min over steps of clearance(r) - keep-out
  double max_speed_mps = 0.0;
  std::vector<Eigen::Vector3d> refs;  // one per step
  std::size_t overrun_steps = 0;
};

Flight fly(LfcGenerator& g, const std::function<TrajectorySample(double)>& leader,
           const std::function<std::vector<ObstacleState>(double)>& obstacles, double seconds, Eigen::Vector3d start) {
  Flight f;
  g.reset(start);
  VehicleSample v{start, Eigen::Vector3d::Zero()};
  for (int k = 0; k * 0.01 < seconds; ++k) {
    const double t = k * 0.01;
    const std::vector<ObstacleState> obs = obstacles(t);
    EXPECT_EQ(g.step(leader(t), v, obs, 0.01), Status::ok);
    v = {g.output().pos_W_m, g.output().vel_W_mps};
    for (const ObstacleState& o : obs) {
      f.min_keep_out_clearance_m = std::min(f.min_keep_out_clearance_m, o.clearance_m(v.pos_W_m) - g.keep_out_m());
    }
    f.max_speed_mps = std::max(f.max_speed_mps, v.vel_W_mps.norm());
    if (g.state().overrun_obstacles > 0) ++f.overrun_steps;
    f.refs.push_back(v.pos_W_m);
  }
  return f;
}

TEST(LfcGenerator, AConvergingPairPushesTheReferenceOutOfThePinch) {
  // Two columns converging at 0.1 m/s from +x and -x on a hovering leader: they meet at its
  // position at t = 10 s. The reference leaves sideways and keeps its keep-out from both.
  LfcGenerator g(default_lfc(), kBody);
  const Flight f = fly(
      g, [](double) { return at_rest({0, 0, 1}); },
      [](double t) {
        return std::vector<ObstacleState>{column({-1.0 + 0.1 * t, 0, 1}, {0.1, 0, 0}),
                                          column({1.0 - 0.1 * t, 0, 1}, {-0.1, 0, 0})};
      },
      20.0, {0, 0, 1});
  EXPECT_GE(f.min_keep_out_clearance_m, -0.005);
  EXPECT_GT(f.refs[1000].y(), 0.3);  // out to the preferred side (+y for a hovering leader)
  EXPECT_EQ(f.overrun_steps, 0u);
}

TEST(LfcGenerator, APassageNarrowerThanTheVehicleIsClosed) {
  // Two columns whose surfaces are 0.40 m apart (the keep-out needs 2 x 0.38 m), the leader flying
  // straight between them at 0.3 m/s and on: the reference holds before the gap instead of being
  // pulled through, however far the leader gets.
  LfcGenerator g(default_lfc(), kBody);
  const std::vector<ObstacleState> gate = {column({0, -0.55, 1}), column({0, 0.55, 1})};
  const Flight f = fly(
      g,
      [](double t) {
        TrajectorySample s;
        s.pos_W_m = {-2.0 + 0.3 * t, 0, 1};
        s.vel_W_mps = {0.3, 0, 0};
        return s;
      },
      [&](double) { return gate; }, 40.0, {-2, 0, 1});
  EXPECT_GE(f.min_keep_out_clearance_m, -0.005);
  double max_x = -1e9;
  for (const Eigen::Vector3d& r : f.refs) max_x = std::max(max_x, r.x());
  EXPECT_LT(max_x, 0.0) << "the reference went through the gap";
  // The leader's pull is bounded: held off, the reference does not creep toward the gap.
  EXPECT_LT((f.refs.back() - f.refs[f.refs.size() - 500]).norm(), 0.01);
}

TEST(LfcGenerator, ALeaderInsideAZoneGivesAReferenceThatRestsOutside) {
  // Hover point inside the detection zone of a wide column (0.2 m from its surface): the
  // reference settles (no oscillation) outside the keep-out and stays there.
  LfcGenerator g(default_lfc(), kBody);
  ObstacleState wide = column({0, 0, 1});
  wide.radius_m = 0.8;
  wide.zone_radius_m = 1.2;
  const Flight f = fly(
      g, [](double) { return at_rest({1.0, 0.05, 1}); }, [&](double) { return std::vector<ObstacleState>{wide}; },
      20.0, {1.0, 0.05, 1});
  // It starts inside the keep-out (on the leader), leaves it and, over the last 10 s, stays
  // outside and moves less than 1 mm.
  double spread = 0.0;
  for (std::size_t k = f.refs.size() - 1000; k < f.refs.size(); ++k) {
    spread = std::max(spread, (f.refs[k] - f.refs.back()).norm());
    EXPECT_GE(wide.clearance_m(f.refs[k]) - g.keep_out_m(), -0.005) << "step " << k;
  }
  EXPECT_LT(spread, 1e-3);
  // And it rests near the zone's boundary, not far beyond it.
  EXPECT_LT(wide.clearance_m(f.refs.back()), wide.zone_radius_m - wide.radius_m + 0.1);
}

TEST(LfcGenerator, TheKeepOutHoldsAgainstAnObstacleFromBehind) {
  // A column overtaking a hovering leader at 0.9 m/s (it passes right through the hover point):
  // the barrier brakes and moves the reference before the field alone could.
  LfcGenerator g(default_lfc(), kBody);
  const Flight f = fly(
      g, [](double) { return at_rest({0, 0, 1}); },
      [](double t) { return std::vector<ObstacleState>{column({-3.0 + 0.9 * t, 0.02, 1}, {0.9, 0, 0})}; }, 8.0,
      {0, 0, 1});
  EXPECT_GE(f.min_keep_out_clearance_m, -0.005);
  EXPECT_LE(f.max_speed_mps, default_lfc().max_ref_speed_mps + 1e-9);
  EXPECT_EQ(f.overrun_steps, 0u);
}

TEST(LfcGenerator, AnObstacleFasterThanTheReferenceIsReportedAsOverrun) {
  LfcGenerator g(default_lfc(), kBody);
  const Flight f = fly(
      g, [](double) { return at_rest({0, 0, 1}); },
      [](double t) { return std::vector<ObstacleState>{column({-6.0 + 6.0 * t, 0.0, 1}, {6.0, 0, 0})}; }, 2.0,
      {0, 0, 1});
  EXPECT_GT(f.overrun_steps, 0u);
  EXPECT_LE(f.max_speed_mps, default_lfc().max_ref_speed_mps + 1e-9);  // still bounded
}

TEST(LfcGenerator, ConsensusTermHoldsTheReferenceBackWhenTheVehicleLags) {
  // The paper's K_P "position consensus": with the vehicle stuck (a blocked or saturated
  // vehicle), the reference settles between the leader and the vehicle at K_P / (K_CL + K_P) of
  // the way back, and without K_P on the leader.
  auto settle = [](double k_p) {
    LfcConfig c = default_lfc();
    c.k_p.setConstant(k_p);
    c.k_d.setZero();
    LfcGenerator g(c, kBody);
    g.reset({0, 0, 1});
    const VehicleSample stuck{{0, 0, 1}, Eigen::Vector3d::Zero()};
    for (int k = 0; k < 3000; ++k) EXPECT_EQ(g.step(at_rest({0.5, 0, 1}), stuck, {}, 0.01), Status::ok);
    return g.output().pos_W_m.x();
  };
  EXPECT_NEAR(settle(0.0), 0.5, 1e-6);
  EXPECT_NEAR(settle(2.5), 0.25, 1e-6);  // K_P = K_CL: half way
}

TEST(LfcGenerator, NanInputsAreRejectedAndOutputHeld) {
  LfcGenerator g(default_lfc(), kBody);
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
  LfcGenerator g(default_lfc(), kBody);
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
  LfcGenerator g(c, kBody);
  const std::vector<ObstacleState> obs(5, column({5, 5, 1}));
  ASSERT_EQ(g.step(at_rest({0, 0, 1}), {{0, 0, 1}, Eigen::Vector3d::Zero()}, obs, 0.01), Status::ok);
  EXPECT_EQ(g.state().obstacles_ignored, 3u);
}

// ---- a fleet

TEST(Fleet, AFleetOfOneIsTheSingleGeneratorBitForBit) {
  // GIVEN the same leader and obstacle, one generator stepped alone and one stepped as a fleet of
  // one (no other vehicle, offset zero), each following its own output exactly, THEN every
  // output is the same bit for bit.
  const Trajectory c = Trajectory::circle({0, 0, 1.2}, 1.5, 0.3, 0.0);
  LfcGenerator alone(default_lfc(), kBody), fleet(default_lfc(), kBody);
  const std::vector<ObstacleState> obs{column({-1.425, -0.02, 1.2})};
  VehicleSample va{{1.5, 0, 1.2}, Eigen::Vector3d::Zero()}, vf = va;
  double t = 0, strongest = 0.0;
  for (int k = 0; k < 3000; ++k, t += 0.01) {
    ASSERT_EQ(alone.step(c.sample(t), va, obs, 0.01), Status::ok);
    strongest = std::max(strongest, alone.state().max_field);
    ASSERT_EQ(fleet.step(c.sample(t), vf, obs, Fleet{}, 0.01), Status::ok);
    ASSERT_EQ(alone.output().pos_W_m, fleet.output().pos_W_m) << "step " << k;
    ASSERT_EQ(alone.output().vel_W_mps, fleet.output().vel_W_mps) << "step " << k;
    ASSERT_EQ(alone.output().acc_W_mps2, fleet.output().acc_W_mps2) << "step " << k;
    va = {alone.output().pos_W_m, alone.output().vel_W_mps};
    vf = {fleet.output().pos_W_m, fleet.output().vel_W_mps};
  }
  EXPECT_GT(strongest, 0.01) << "the run went through the obstacle's field";
}

TEST(Fleet, EachVehicleFollowsTheLeaderShiftedByItsOffset) {
  LfcGenerator g(default_lfc(), kBody);
  const Trajectory c = Trajectory::circle({0, 0, 1.2}, 1.5, 0.1, 0.0);
  const Eigen::Vector3d d(0.5, -0.4, 0.2);
  g.reset({0, 0, 1.0});
  VehicleSample v{{0, 0, 1.0}, Eigen::Vector3d::Zero()};
  double t = 0;
  for (int k = 0; k < 3000; ++k, t += 0.01) {
    ASSERT_EQ(g.step(c.sample(t), v, {}, Fleet{d, {}}, 0.01), Status::ok);
    v = {g.output().pos_W_m, g.output().vel_W_mps};
  }
  EXPECT_LT((g.output().pos_W_m - (c.sample(t).pos_W_m + d)).norm(), 1e-3);
}

TEST(Fleet, TheConsensusTermPullsTowardTheNeighboursSlotsAndOnlyNeighbours) {
  // GIVEN vehicle i at its slot (L + d_i) and a neighbour 0.4 m to the +y of its own slot, far
  // enough not to be an obstacle, THEN i's reference moves +y by K_F * 0.4 / (1 + K_ob + K_D).
  const LfcConfig cfg = default_lfc();
  const Eigen::Vector3d L(0, 0, 1.2), di(0, 0, 0), dj(3.0, 0, 0);
  FleetMember j;
  j.pos_W_m = L + dj + Eigen::Vector3d(0, 0.4, 0);
  j.offset_m = dj;
  j.body_radius_m = kBody;
  j.neighbour = true;
  LfcGenerator g(cfg, kBody);
  g.reset(L + di);
  ASSERT_EQ(g.step(at_rest(L), {L + di, Eigen::Vector3d::Zero()}, {}, Fleet{di, {&j, 1}}, 0.01), Status::ok);
  const double expected = cfg.k_f.y() * 0.4 / (1.0 + cfg.k_ob.y() + cfg.k_d.y());
  EXPECT_NEAR(g.output().vel_W_mps.y(), std::min(expected, cfg.max_ref_accel_mps2 * 0.01), 1e-12);
  EXPECT_NEAR(g.state().formation_term_mps.y(), cfg.k_f.y() * 0.4, 1e-12);
  // Not a neighbour (no edge of the graph): no consensus pull; it is still an obstacle.
  j.neighbour = false;
  LfcGenerator h(cfg, kBody);
  h.reset(L + di);
  ASSERT_EQ(h.step(at_rest(L), {L + di, Eigen::Vector3d::Zero()}, {}, Fleet{di, {&j, 1}}, 0.01), Status::ok);
  EXPECT_TRUE(h.output().vel_W_mps.isZero(1e-12));
  EXPECT_TRUE(h.state().formation_term_mps.isZero(0.0));
}

TEST(Fleet, TwoVehiclesHeadOnPassOnOppositeSidesAndKeepTheirDistance) {
  // GIVEN two vehicles swapping places along x (their slots of a hovering leader are each other's
  // start), each following its reference exactly and seeing the other as it is, THEN they pass on
  // opposite sides (each on its own right), never closer than their radii plus 0.2 m, and arrive.
  const LfcConfig cfg = default_lfc();
  const Eigen::Vector3d L(0, 0, 1.2), d_a(1.5, 0, 0), d_b(-1.5, 0, 0);
  LfcGenerator a(cfg, kBody), b(cfg, kBody);
  a.reset(L + d_b);  // each starts at the other's slot
  b.reset(L + d_a);
  double min_dist = 1e9, closest_dx = 1e9, ya_crossing = 0.0, yb_crossing = 0.0;
  for (int k = 0; k < 3000; ++k) {
    const LfcOutput oa = a.output(), ob = b.output();
    const FleetMember ma{oa.pos_W_m, oa.vel_W_mps, d_a, kBody, true}, mb{ob.pos_W_m, ob.vel_W_mps, d_b, kBody, true};
    ASSERT_EQ(a.step(at_rest(L), {oa.pos_W_m, oa.vel_W_mps}, {}, Fleet{d_a, {&mb, 1}}, 0.01), Status::ok);
    ASSERT_EQ(b.step(at_rest(L), {ob.pos_W_m, ob.vel_W_mps}, {}, Fleet{d_b, {&ma, 1}}, 0.01), Status::ok);
    const Eigen::Vector3d pa = a.output().pos_W_m, pb = b.output().pos_W_m;
    min_dist = std::min(min_dist, (pa - pb).norm());
    if (std::abs(pa.x() - pb.x()) < closest_dx) {  // where they pass each other
      closest_dx = std::abs(pa.x() - pb.x());
      ya_crossing = pa.y();
      yb_crossing = pb.y();
    }
  }
  EXPECT_GE(min_dist, 2 * kBody + 0.2);
  ASSERT_LT(closest_dx, 0.05) << "they did pass each other";
  // a moves +x (from -1.5 to +1.5): its right is -y; b moves -x: its right is +y.
  EXPECT_LT(ya_crossing, -0.1);
  EXPECT_GT(yb_crossing, 0.1);
  EXPECT_LT((a.output().pos_W_m - (L + d_a)).norm(), 0.02) << "a arrived";
  EXPECT_LT((b.output().pos_W_m - (L + d_b)).norm(), 0.02) << "b arrived";
}

TEST(Fleet, AnotherVehicleIsASphereOfItsRadiusPlusTheMarginMovingWithIt) {
  const LfcConfig cfg = default_lfc();
  LfcGenerator g(cfg, kBody);
  const FleetMember m{{1, 2, 1}, {0.3, 0, 0}, {0, 0, 0}, 0.2, false};
  const ObstacleState o = g.vehicle_obstacle(m);
  EXPECT_TRUE(o.valid());
  EXPECT_TRUE(o.vehicle);
  EXPECT_EQ(o.shape, Shape::sphere);
  EXPECT_DOUBLE_EQ(o.radius_m, 0.2 + cfg.vehicle_margin_m);
  EXPECT_DOUBLE_EQ(o.zone_radius_m, 0.2 + cfg.vehicle_margin_m + cfg.vehicle_zone_m);
  EXPECT_EQ(o.vel_W_mps, m.vel_W_mps);
  // The keep-out from it: the sum of the radii plus both margins.
  EXPECT_DOUBLE_EQ(o.radius_m + g.keep_out_m(), 0.2 + kBody + cfg.vehicle_margin_m + cfg.margin_m);
}

TEST(Fleet, ANonFiniteMemberIsRejected) {
  LfcGenerator g(default_lfc(), kBody);
  const FleetMember m{{kNan, 0, 1}, {0, 0, 0}, {0, 0, 0}, kBody, true};
  EXPECT_EQ(g.step(at_rest({0, 0, 1}), {{0, 0, 1}, Eigen::Vector3d::Zero()}, {}, Fleet{{}, {&m, 1}}, 0.01),
            Status::nonfinite_input);
}

TEST(LfcConfig, BadValueNamesKeyAndRange) {
  const auto s = lfc::config::Section::load_string("k_ob: [1, 1, -2]\n", "g.yaml");
  EXPECT_EQ(error_of([&] { (void)LfcConfig::from_section(s); }), "g.yaml:1: k_ob: z = -2 is out of range [0, 100]");
  const auto u = lfc::config::Section::load_string("k_obs: [1, 1, 1]\n", "g.yaml");
  EXPECT_EQ(error_of([&] { (void)LfcConfig::from_section(u); }), "g.yaml:1: k_obs: unknown key");
  LfcConfig c;
  c.zone_sigmas = 0.1;
  EXPECT_EQ(error_of([&] { LfcGenerator g(c, kBody); }), "lfc: zone_sigmas: 0.1 is out of range [0.5, 10]");
}

TEST(LfcConfig, EveryNumberKeyIsReadIntoItsMember) {
  const lfc::test::KeyValues want = {
      {"zone_sigmas", 3},          {"cutoff_sigmas", 5},        {"lateral_gain", 2},     {"lateral_ramp_m", 0.3},
      {"tie_break_m", 0.06},       {"core_m", 0.07},            {"min_relative_speed_mps", 0.03},
      {"max_ref_speed_mps", 4},    {"max_pull_mps", 2.5},       {"margin_m", 0.2},       {"barrier_rate_ps", 3},
      {"max_ref_accel_mps2", 4},   {"vehicle_margin_m", 0.25},  {"vehicle_zone_m", 0.5}, {"max_obstacles", 64}};
  const LfcConfig c = LfcConfig::from_section(lfc::config::Section::load_string(lfc::test::yaml_lines(want), "g.yaml"));
  lfc::test::expect_members(c, LfcConfig::number_keys(), want);
  lfc::test::expect_members(c, LfcConfig::integer_keys(), want);
}

TEST(LfcConfig, LoadingAndValidateRefuseEachTableKeyOutsideItsRange) {
  const auto load = [](const std::string& k, const std::string& v) {
    (void)LfcConfig::from_section(lfc::config::Section::load_string(k + ": " + v + "\n", "g.yaml"));
  };
  const auto validate = [](const LfcConfig& c) { c.validate(lfc::Checker("lfc")); };
  lfc::test::expect_loading_refuses_each_key(LfcConfig::number_keys(), load);
  lfc::test::expect_loading_refuses_each_key(LfcConfig::integer_keys(), load);
  lfc::test::expect_validation_refuses_each_key(LfcConfig::number_keys(), LfcConfig{}, validate, "lfc: ");
  lfc::test::expect_validation_refuses_each_key(LfcConfig::integer_keys(), LfcConfig{}, validate, "lfc: ");
  EXPECT_EQ(error_of([&] { load("tie_break_m", "0.5"); }), "g.yaml:1: tie_break_m: must be at most lateral_ramp_m (0.2)");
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
  // The IDL's per-obstacle zone gain and extent reach the generator.
  v.zone_gain_mps = {2.0, 3.0, 1.0};
  v.zone_extent_m = {0.1, 0.2, 0.3};
  const ObstacleState tuned = ObstacleState::from(v);
  EXPECT_EQ(tuned.gain_mps, Eigen::Vector3d(2.0, 3.0, 1.0));
  EXPECT_EQ(tuned.extent_m, Eigen::Vector3d(0.1, 0.2, 0.3));
  EXPECT_TRUE(tuned.valid());
}

}  // namespace
