// Obstacle bodies without DDS: the stale-body rule (kept for the timeout after the last accepted
// pose, then dropped once, back with the next pose), bad samples counted and dropped, velocity
// from the vehicle's filter, and the merge with the ObstacleArray (array first, a body replaces
// the array's obstacle of its id, the 32-obstacle bound, zone gain and extent carried through).
// Time is a number passed in: the poses are made here with their stamps (no clock, no fake).
#include "lfc/mocap/obstacle_bodies.hpp"
#include "raw_pose.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

namespace lfc::mocap {
namespace {

using test::kMs;
using test::kT0;
constexpr std::int64_t kLatency = 5 * kMs;
constexpr std::int64_t kTimeout = 500 * kMs;

/// A pose captured at capture_mono and received kLatency later.
RawPose pose_at(const Eigen::Vector3d& p, std::int64_t capture_mono) { return test::raw_at(p, capture_mono, kLatency); }

Obstacle pole(std::uint32_t id) {
  Obstacle o;
  o.id = id;
  o.shape = ObstacleShape::Cylinder;
  o.radius_m = 0.35;
  o.height_m = 2.4;
  o.detection_radius_m = 0.75;
  o.zone_gain_mps = {6.0, 6.0, 0.5};
  o.zone_extent_m = {0.18, 0.18, 0.4};
  return o;
}

ObstacleSet array_of(std::initializer_list<std::uint32_t> ids) {
  ObstacleSet s;
  s.stamp_ns = kT0 - 100 * kMs;
  for (const std::uint32_t id : ids) {
    Obstacle& o = s.items[s.count++];
    o = pole(id);
    o.shape = ObstacleShape::Sphere;
    o.radius_m = 0.2;
    o.pos_W_m = {9.0, 9.0, 1.0};
  }
  return s;
}

TEST(ObstacleBody, IsKeptForTheTimeoutAfterItsLastPoseThenDroppedOnceAndBackWithTheNextPose) {
  ObstacleBody b(pole(1), MocapConfig{}, kTimeout);
  EXPECT_FALSE(b.live());
  EXPECT_EQ(b.update(kT0), BodyChange::None) << "nothing received: nothing to report";
  ASSERT_EQ(b.add(pose_at({1, 0, 1.2}, kT0)), MocapVerdict::Accepted);
  EXPECT_TRUE(b.live());
  EXPECT_EQ(b.update(kT0 + kLatency), BodyChange::Appeared);
  EXPECT_EQ(b.update(kT0 + kLatency), BodyChange::None) << "reported once";
  const std::int64_t last = kT0 + kLatency;  // the receipt of the last accepted pose
  EXPECT_EQ(b.last_pose_ns(), last);
  EXPECT_EQ(b.expires_ns(), last + kTimeout);
  // Kept, at its last estimate, for the whole timeout ...
  EXPECT_EQ(b.update(last + kTimeout), BodyChange::None);
  EXPECT_TRUE(b.live());
  EXPECT_EQ(b.obstacle().pos_W_m, (Vec3{1, 0, 1.2}));
  // ... dropped once past it.
  EXPECT_EQ(b.update(last + kTimeout + 1), BodyChange::Dropped);
  EXPECT_FALSE(b.live());
  EXPECT_EQ(b.expires_ns(), std::numeric_limits<std::int64_t>::max());
  EXPECT_EQ(b.update(last + 2 * kTimeout), BodyChange::None) << "dropped once";
  EXPECT_EQ(b.drops(), 1u);
  // The next pose brings it back (the filter restarts after the gap: any finite pose is taken).
  ASSERT_EQ(b.add(pose_at({-1, 0.5, 1.2}, last + 3 * kTimeout)), MocapVerdict::Accepted);
  EXPECT_EQ(b.update(last + 3 * kTimeout + kLatency), BodyChange::Appeared);
  EXPECT_EQ(b.obstacle().pos_W_m, (Vec3{-1, 0.5, 1.2}));
  EXPECT_EQ(b.appearances(), 2u);
}

TEST(ObstacleBody, BadSamplesAreCountedAndDroppedAndDoNotKeepItAlive) {
  MocapConfig cfg;
  cfg.reacquire_after_ms = 1000;  // longer than the timeout: the jumps stay rejected meanwhile
  ObstacleBody b(pole(1), cfg, kTimeout);
  ASSERT_EQ(b.add(pose_at({1, 0, 1.2}, kT0)), MocapVerdict::Accepted);
  ASSERT_EQ(b.update(kT0 + kLatency), BodyChange::Appeared);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::int64_t t = kT0;
  for (int i = 0; i < 60; ++i) {  // up to 600 ms of garbage: NaN and 20 m jumps alternately
    t += 10 * kMs;
    const Eigen::Vector3d p = i % 2 == 0 ? Eigen::Vector3d(nan, 0, 1.2) : Eigen::Vector3d(21, 0, 1.2);
    const MocapVerdict v = b.add(pose_at(p, t));
    ASSERT_NE(v, MocapVerdict::Accepted) << "sample " << i;
    if (b.update(t + kLatency) == BodyChange::Dropped) break;
  }
  EXPECT_FALSE(b.live()) << "rejected samples are no poses: the body went stale";
  EXPECT_EQ(b.obstacle().pos_W_m, (Vec3{1, 0, 1.2})) << "no bad sample reached the estimate";
  EXPECT_GT(b.counters().rejected_nan.load(), 20u);
  EXPECT_GT(b.counters().rejected_jump.load(), 20u);
  EXPECT_EQ(b.rejected(), b.counters().rejected_nan.load() + b.counters().rejected_jump.load());
  EXPECT_EQ(b.counters().accepted.load(), 1u);
}

TEST(ObstacleBody, VelocityComesFromTheVehiclesFilterAndTheStampIsWhereThePositionRefersTo) {
  ObstacleBody b(pole(1), MocapConfig{}, kTimeout);
  const Eigen::Vector3d v(-0.1, 0.05, 0);
  std::int64_t t = kT0;
  for (int i = 0; i < 200; ++i, t += 10 * kMs) {
    ASSERT_EQ(b.add(pose_at(Eigen::Vector3d(1.5, 0, 1.2) + v * (i * 0.01), t)), MocapVerdict::Accepted);
  }
  const Obstacle& o = b.obstacle();
  EXPECT_NEAR(o.vel_W_mps[0], -0.1, 0.01);
  EXPECT_NEAR(o.vel_W_mps[1], 0.05, 0.01);
  EXPECT_NEAR(o.vel_W_mps[2], 0.0, 0.01);
  // Latency compensation as for the vehicle: the position at the receipt, stamped so.
  const std::int64_t last_capture = t - 10 * kMs;
  EXPECT_EQ(o.stamp_ns, last_capture + kLatency);
  EXPECT_NEAR(o.pos_W_m[0], 1.5 - 0.1 * (199 * 0.01 + 0.005), 0.002);
  // The configured shape and zone are carried as they are.
  EXPECT_EQ(o.id, 1u);
  EXPECT_EQ(o.radius_m, 0.35);
  EXPECT_EQ(o.height_m, 2.4);
  EXPECT_EQ(o.detection_radius_m, 0.75);
  EXPECT_EQ(o.zone_gain_mps, (Vec3{6.0, 6.0, 0.5}));
  EXPECT_EQ(o.zone_extent_m, (Vec3{0.18, 0.18, 0.4}));
}

TEST(ObstacleMerge, ArrayFirstThenLiveBodiesAndABodyReplacesTheArraysObstacleOfItsId) {
  ObstacleMerge m({pole(1), pole(7)}, MocapConfig{}, kTimeout);
  m.set_array(array_of({5, 7, 8}));
  ObstacleSet out;
  m.merge(out);
  ASSERT_EQ(out.count, 3u) << "no body seen yet: the array as it is";
  EXPECT_EQ(out.items[1].id, 7u);
  EXPECT_EQ(out.items[1].shape, ObstacleShape::Sphere);

  ASSERT_EQ(m.body(1).add(pose_at({0.5, 0.5, 1.2}, kT0)), MocapVerdict::Accepted);  // body 7
  const ObstacleMerge::Changes c = m.update(kT0 + kLatency);
  EXPECT_EQ(c.appeared, 0b10u);
  EXPECT_EQ(c.dropped, 0u);
  m.merge(out);
  ASSERT_EQ(out.count, 3u);
  EXPECT_EQ(out.items[0].id, 5u);
  EXPECT_EQ(out.items[1].id, 8u);
  EXPECT_EQ(out.items[2].id, 7u) << "the body, after the array";
  EXPECT_EQ(out.items[2].shape, ObstacleShape::Cylinder) << "the body's configured shape, not the array's";
  EXPECT_EQ(out.items[2].pos_W_m, (Vec3{0.5, 0.5, 1.2}));
  EXPECT_EQ(out.items[2].zone_gain_mps, (Vec3{6.0, 6.0, 0.5}));
  EXPECT_EQ(m.last_replaced(), 1u);
  EXPECT_EQ(out.stamp_ns, kT0) << "the newest stamp: the body's (its first pose, not predicted: its capture)";
  EXPECT_EQ(m.next_expiry_ns(), kT0 + kLatency + kTimeout);

  // Body 7 goes stale: dropped, and the array's obstacle 7 is back.
  EXPECT_EQ(m.update(kT0 + kLatency + kTimeout + 1).dropped, 0b10u);
  m.merge(out);
  ASSERT_EQ(out.count, 3u);
  EXPECT_EQ(out.items[1].id, 7u);
  EXPECT_EQ(out.items[1].shape, ObstacleShape::Sphere);
  EXPECT_EQ(m.last_replaced(), 0u);
  EXPECT_EQ(m.next_expiry_ns(), std::numeric_limits<std::int64_t>::max());
}

TEST(ObstacleMerge, BodiesOnlyAndTheBoundOf32) {
  std::vector<Obstacle> shapes;
  for (std::uint32_t id = 100; id < 104; ++id) shapes.push_back(pole(id));
  ObstacleMerge m(shapes, MocapConfig{}, kTimeout);
  ObstacleSet out;
  m.merge(out);
  EXPECT_EQ(out.count, 0u) << "nothing received";
  for (std::size_t i = 0; i < 4; ++i) {
    ASSERT_EQ(m.body(i).add(pose_at({static_cast<double>(i), 0, 1}, kT0)), MocapVerdict::Accepted);
  }
  EXPECT_EQ(m.update(kT0 + kLatency).appeared, 0b1111u);
  // A full array (32) leaves no room: the bodies are left out and counted.
  ObstacleSet full;
  for (std::uint32_t id = 0; id < kMaxObstacles; ++id) full.items[full.count++] = pole(id);
  m.set_array(full);
  m.merge(out);
  EXPECT_EQ(out.count, kMaxObstacles);
  EXPECT_EQ(m.last_left_out(), 4u);
  // 30 in the array: two bodies fit, in configuration order.
  full.count = 30;
  m.set_array(full);
  m.merge(out);
  ASSERT_EQ(out.count, kMaxObstacles);
  EXPECT_EQ(out.items[30].id, 100u);
  EXPECT_EQ(out.items[31].id, 101u);
  EXPECT_EQ(m.last_left_out(), 2u);

  const std::vector<Obstacle> too_many(kMaxObstacles + 1, pole(1));
  EXPECT_THROW({ ObstacleMerge bad(too_many, MocapConfig{}, kTimeout); }, std::invalid_argument);
  EXPECT_THROW({ ObstacleBody bad(pole(1), MocapConfig{}, 0); }, std::invalid_argument);
}

}  // namespace
}  // namespace lfc::mocap
