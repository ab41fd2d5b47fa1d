#include "lfc/mocap/obstacle_bodies.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace lfc::mocap {

const char* to_string(BodyChange c) noexcept {
  switch (c) {
    case BodyChange::None: return "none";
    case BodyChange::Appeared: return "appeared";
    case BodyChange::Dropped: return "dropped";
  }
  return "unknown";
}

ObstacleBody::ObstacleBody(const Obstacle& shape, const MocapConfig& filter, std::int64_t timeout_ns)
    : processor_(filter), obstacle_(shape), timeout_ns_(timeout_ns) {
  if (timeout_ns <= 0) throw std::invalid_argument("ObstacleBody: timeout_ns must be > 0");
  obstacle_.pos_W_m = {};
  obstacle_.vel_W_mps = {};
  obstacle_.stamp_ns = 0;
}

MocapVerdict ObstacleBody::add(const RawPose& raw) noexcept {
  MocapState s;
  const MocapVerdict v = processor_.process(raw, s);
  if (v != MocapVerdict::Accepted) return v;
  last_ = s;
  obstacle_.pos_W_m = s.pos_W_m;
  // Until the filter has two samples its velocity is 0 with a wide variance: say 0, as it does.
  obstacle_.vel_W_mps = s.vel_valid ? s.vel_W_mps : Vec3{};
  obstacle_.stamp_ns = s.valid_at_ns;
  live_ = true;
  return v;
}

BodyChange ObstacleBody::update(std::int64_t now_ns) noexcept {
  // Kept for timeout_ns after its last pose's receipt; dropped once that has passed.
  if (live_ && now_ns - last_.receive_ns > timeout_ns_) live_ = false;
  if (live_ == reported_live_) return BodyChange::None;
  reported_live_ = live_;
  if (live_) {
    ++appearances_;
    return BodyChange::Appeared;
  }
  ++drops_;
  return BodyChange::Dropped;
}

std::uint64_t ObstacleBody::rejected() const noexcept {
  const MocapCounters& c = processor_.counters();
  return c.received.load(std::memory_order_relaxed) - c.accepted.load(std::memory_order_relaxed);
}

ObstacleMerge::ObstacleMerge(const std::vector<Obstacle>& shapes, const MocapConfig& filter,
                             std::int64_t timeout_ns) {
  if (shapes.size() > kMaxObstacles) {
    throw std::invalid_argument("ObstacleMerge: at most " + std::to_string(kMaxObstacles) + " bodies");
  }
  bodies_.reserve(shapes.size());
  for (const Obstacle& s : shapes) bodies_.push_back(std::make_unique<ObstacleBody>(s, filter, timeout_ns));
}

ObstacleMerge::Changes ObstacleMerge::update(std::int64_t now_ns) noexcept {
  Changes c;
  for (std::size_t i = 0; i < bodies_.size(); ++i) {
    switch (bodies_[i]->update(now_ns)) {
      case BodyChange::Appeared: c.appeared |= std::uint64_t{1} << i; break;
      case BodyChange::Dropped: c.dropped |= std::uint64_t{1} << i; break;
      case BodyChange::None: break;
    }
  }
  return c;
}

void ObstacleMerge::merge(ObstacleSet& out) noexcept {
  out.count = 0;
  out.stamp_ns = array_.stamp_ns;
  last_replaced_ = 0;
  last_left_out_ = 0;
  const auto replaced_by_body = [this](std::uint32_t id) {
    return std::any_of(bodies_.begin(), bodies_.end(),
                       [id](const auto& b) { return b->live() && b->obstacle().id == id; });
  };
  const std::size_t n_array = std::min(array_.count, kMaxObstacles);
  for (std::size_t i = 0; i < n_array; ++i) {
    const Obstacle& o = array_.items[i];
    if (replaced_by_body(o.id)) {
      ++last_replaced_;
      continue;
    }
    out.items[out.count++] = o;
  }
  for (const auto& b : bodies_) {
    if (!b->live()) continue;
    if (out.count >= kMaxObstacles) {
      ++last_left_out_;
      continue;
    }
    out.items[out.count++] = b->obstacle();
    out.stamp_ns = std::max(out.stamp_ns, b->obstacle().stamp_ns);
  }
}

std::int64_t ObstacleMerge::next_expiry_ns() const noexcept {
  std::int64_t t = std::numeric_limits<std::int64_t>::max();
  for (const auto& b : bodies_) t = std::min(t, b->expires_ns());
  return t;
}

}  // namespace lfc::mocap
