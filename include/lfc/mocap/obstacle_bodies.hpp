#pragma once
// Obstacle rigid bodies tracked by the mocap, and their merge with the ObstacleArray: pure (no
// DDS, no clock reads, no logging), the arithmetic behind lfc::dds::ObstacleInput.
//
//   RawPose of body i ─► its own MocapProcessor (the vehicle's chain, same MocapConfig: frame,
//   stamps, NaN / future / stale / out-of-order / jump checks, velocity Kalman filter, latency
//   compensation) ─► ObstacleBody (last estimate, liveness)
//   ObstacleMerge: the newest ObstacleArray's obstacles + every live body ─► one ObstacleSet
//
// The stale-body rule: a body appears with its first accepted pose. Without an accepted pose it
// stays in the set, at its last estimate (position, velocity, stamp = the instant the position
// refers to), for timeout_ns after the receipt of its last accepted pose
// (dds.obstacles.body_timeout_ms); update() at a later instant drops it (BodyChange::Dropped,
// reported once) until its next accepted pose makes it appear again (BodyChange::Appeared).
// Rejected samples (NaN, jumps, ...) are counted by the body's processor and change nothing else.
//
// The merge: the array's obstacles first, in their order, then the live bodies in configuration
// order. A live body replaces an array obstacle with the same id (the mocap's measurement wins
// over a second-hand copy of it). What does not fit in kMaxObstacles is left out; both are
// counted by the last merge.
//
// Threading: one owner thread; MocapCounters may be read from any thread (atomics).
// RT-safe after construction (no allocation, lock or exception); constructors allocate and throw
// std::invalid_argument (a bad filter configuration, a timeout <= 0, too many bodies).

#include "lfc/common/values.hpp"
#include "lfc/mocap/filter.hpp"

#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

namespace lfc::mocap {

enum class BodyChange : std::uint8_t { None, Appeared, Dropped };
[[nodiscard]] const char* to_string(BodyChange c) noexcept;

class ObstacleBody {
 public:
  /// `shape`: id, shape, radius_m, height_m, detection_radius_m, zone_gain_mps, zone_extent_m
  /// (position, velocity and stamp come from the track).
  ObstacleBody(const Obstacle& shape, const MocapConfig& filter, std::int64_t timeout_ns);

  /// One received pose. Accepted: the estimate is updated and the body is live again.
  MocapVerdict add(const RawPose& raw) noexcept;
  /// Applies the stale rule at now_ns and returns what changed since the previous call.
  BodyChange update(std::int64_t now_ns) noexcept;

  /// In the set: an accepted pose received within the timeout (as of the last add / update).
  [[nodiscard]] bool live() const noexcept { return live_; }
  /// The obstacle as the guidance gets it; meaningful once an accepted pose arrived.
  [[nodiscard]] const Obstacle& obstacle() const noexcept { return obstacle_; }
  [[nodiscard]] const MocapState& last() const noexcept { return last_; }
  /// Receipt (CLOCK_MONOTONIC) of the last accepted pose; 0 before the first.
  [[nodiscard]] std::int64_t last_pose_ns() const noexcept { return last_.receive_ns; }
  /// When a live body is dropped unless a pose arrives; max() when it is not live.
  [[nodiscard]] std::int64_t expires_ns() const noexcept {
    return live_ ? last_.receive_ns + timeout_ns_ : std::numeric_limits<std::int64_t>::max();
  }
  [[nodiscard]] std::int64_t timeout_ns() const noexcept { return timeout_ns_; }
  [[nodiscard]] const MocapCounters& counters() const noexcept { return processor_.counters(); }
  /// Samples refused so far (received - accepted).
  [[nodiscard]] std::uint64_t rejected() const noexcept;
  [[nodiscard]] std::uint64_t appearances() const noexcept { return appearances_; }
  [[nodiscard]] std::uint64_t drops() const noexcept { return drops_; }

 private:
  MocapProcessor processor_;
  Obstacle obstacle_;
  MocapState last_{};
  std::int64_t timeout_ns_;
  bool live_ = false;
  bool reported_live_ = false;
  std::uint64_t appearances_ = 0;
  std::uint64_t drops_ = 0;
};

class ObstacleMerge {
 public:
  /// One body per entry of `shapes` (at most kMaxObstacles), each with its own processor.
  ObstacleMerge(const std::vector<Obstacle>& shapes, const MocapConfig& filter, std::int64_t timeout_ns);

  [[nodiscard]] std::size_t body_count() const noexcept { return bodies_.size(); }
  [[nodiscard]] ObstacleBody& body(std::size_t i) noexcept { return *bodies_[i]; }
  [[nodiscard]] const ObstacleBody& body(std::size_t i) const noexcept { return *bodies_[i]; }

  /// The newest ObstacleArray's obstacles (replacing the previous array's).
  void set_array(const ObstacleSet& s) noexcept { array_ = s; }
  [[nodiscard]] const ObstacleSet& array() const noexcept { return array_; }

  /// Applies the stale rule to every body at now_ns; bit i of the masks is body i.
  struct Changes {
    std::uint64_t appeared = 0;
    std::uint64_t dropped = 0;
    [[nodiscard]] bool any() const noexcept { return (appeared | dropped) != 0; }
  };
  Changes update(std::int64_t now_ns) noexcept;

  /// The merged set as of the last add / update: array obstacles (those a live body replaces
  /// left out), then live bodies. out.stamp_ns: the newest of the array's and the bodies' stamps.
  void merge(ObstacleSet& out) noexcept;
  /// The earliest expires_ns() of the live bodies (max() when none is live).
  [[nodiscard]] std::int64_t next_expiry_ns() const noexcept;
  /// Of the last merge: array obstacles replaced by a body of the same id, and obstacles left out
  /// beyond kMaxObstacles.
  [[nodiscard]] std::size_t last_replaced() const noexcept { return last_replaced_; }
  [[nodiscard]] std::size_t last_left_out() const noexcept { return last_left_out_; }

 private:
  std::vector<std::unique_ptr<ObstacleBody>> bodies_;
  ObstacleSet array_{};
  std::size_t last_replaced_ = 0;
  std::size_t last_left_out_ = 0;
};

}  // namespace lfc::mocap
