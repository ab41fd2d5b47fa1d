#include "lfc/dds/obstacle_input.hpp"

#include "lfc/common/clock.hpp"
#include "lfc/dds/conversions.hpp"

namespace lfc::dds {

using lfc::config::Range;

ObstacleInputConfig obstacle_input_config_from_section(const lfc::config::Section& s) {
  ObstacleInputConfig c;
  c.max_age_ms = s.number("max_age_ms", c.max_age_ms, Range{1, 60000});
  if (s.has("bodies")) {
    for (const auto& b : s.sections("bodies")) {
      ObstacleBodyConfig body;
      body.topic = b.text("topic");
      if (body.topic.rfind("rt/", 0) != 0) throw b.error("topic", "must start with rt/ (ROS 2 topic mapping)");
      auto& o = body.shape;
      o.id = static_cast<std::uint32_t>(b.integer("id", Range{0, 4294967295.0}));
      o.shape = b.choice("shape", {"cylinder", "sphere"}) == "sphere" ? ObstacleShape::Sphere : ObstacleShape::Cylinder;
      o.radius_m = b.number("radius_m", Range{0.01, 100});
      o.height_m = b.number("height_m", o.shape == ObstacleShape::Sphere ? 0.0 : 2.0, Range{0, 100});
      if (o.shape == ObstacleShape::Cylinder && o.height_m <= 0.0) throw b.error("height_m", "must be > 0 for a cylinder");
      o.detection_radius_m = b.number("detection_radius_m", Range{0.01, 100});
      if (o.detection_radius_m < o.radius_m) throw b.error("detection_radius_m", "must be >= radius_m");
      const auto g = b.numbers<3>("zone_gain_mps", Range{0, 10});
      const auto e = b.numbers<3>("zone_extent_m", Range{0.01, 100});
      o.zone_gain_mps = {g[0], g[1], g[2]};
      o.zone_extent_m = {e[0], e[1], e[2]};
      b.finish();
      c.bodies.push_back(body);
    }
  }
  return c;
}

struct ObstacleInput::Body {
  Body(Participant& p, const ObstacleBodyConfig& c, const mocap::MocapConfig& f)
      : cfg(c), reader(p, c.topic, QosClass::Stream), processor(f) {}
  ObstacleBodyConfig cfg;
  Reader<geometry_msgs::msg::PoseStampedPubSubType> reader;
  mocap::MocapProcessor processor;
  geometry_msgs::msg::PoseStamped msg;
  MocapState last;
  bool have = false;
};

int ObstacleInput::matched_array_writers() const noexcept { return array_reader_.status().matched.load(); }

int ObstacleInput::matched_body_writers(std::size_t i) const noexcept {
  return i < bodies_.size() ? bodies_[i]->reader.status().matched.load() : 0;
}

ObstacleInput::ObstacleInput(Participant& p, const std::string& array_topic, const ObstacleInputConfig& cfg,
                             const mocap::MocapConfig& body_filter)
    : cfg_(cfg), array_reader_(p, array_topic, QosClass::Stream) {
  for (const auto& b : cfg.bodies) bodies_.push_back(std::make_unique<Body>(p, b, body_filter));
}

ObstacleInput::~ObstacleInput() = default;

bool ObstacleInput::poll(ObstacleSet& out, std::int64_t now_mono_ns) {
  bool changed = false;
  fdds::SampleInfo info;
  while (array_reader_.take(array_msg_, info)) {
    ObstacleSet s;
    if (const char* why = obstacles_from_msg(array_msg_, s)) {
      last_error_ = why;
      ++rejected_arrays_;
      continue;
    }
    array_set_ = s;
    changed = true;
  }
  for (auto& b : bodies_) {
    while (b->reader.take(b->msg, info)) {
      MocapState s;
      if (b->processor.process(raw_pose_from_msg(b->msg, lfc::mono_now_ns(), lfc::realtime_now_ns()), s) ==
          mocap::MocapVerdict::Accepted) {
        b->last = s;
        b->have = true;
        changed = true;
      }
    }
  }
  out = array_set_;
  for (const auto& b : bodies_) {
    const bool fresh = b->have && static_cast<double>(now_mono_ns - b->last.capture_stamp_ns) <= cfg_.max_age_ms * 1e6;
    if (!fresh || out.count >= out.items.size()) continue;
    Obstacle o = b->cfg.shape;
    o.pos_W_m = b->last.pos_W_m;
    o.vel_W_mps = b->last.vel_W_mps;
    o.stamp_ns = b->last.capture_stamp_ns;
    out.items[out.count++] = o;
  }
  return changed;
}

}  // namespace lfc::dds
