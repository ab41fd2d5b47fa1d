#include "lfc/dds/obstacle_input.hpp"

#include "lfc/common/clock.hpp"
#include "lfc/dds/conversions.hpp"

#include <set>

namespace lfc::dds {

using lfc::config::Range;

namespace {

constexpr const char* kSourceNames[] = {"array", "bodies", "both"};

std::vector<Obstacle> body_shapes(const ObstacleInputConfig& cfg) {
  std::vector<Obstacle> shapes;
  if (!cfg.reads_bodies()) return shapes;
  for (const auto& b : cfg.bodies) shapes.push_back(b.shape);
  return shapes;
}

}  // namespace

const char* to_string(ObstacleSource s) noexcept { return kSourceNames[static_cast<int>(s)]; }

bool obstacle_source_from_string(const std::string& s, ObstacleSource& out) noexcept {
  for (int i = 0; i < 3; ++i) {
    if (s == kSourceNames[i]) {
      out = static_cast<ObstacleSource>(i);
      return true;
    }
  }
  return false;
}

ObstacleInputConfig obstacle_input_config_from_section(const lfc::config::Section& s, const std::string& vehicle_topic) {
  ObstacleInputConfig c;
  if (s.has("max_age_ms")) {
    // The key of the first version (never read by lfcd): say what replaced it.
    throw s.error("max_age_ms", "renamed body_timeout_ms (how long a body without a pose stays in the set)");
  }
  (void)obstacle_source_from_string(s.choice("source", "both", {"array", "bodies", "both"}), c.source);
  c.body_timeout_ms = s.number("body_timeout_ms", c.body_timeout_ms, Range{10, 10000});
  std::set<std::uint32_t> ids;
  std::set<std::string> topics;
  if (s.has("bodies")) {
    const std::vector<lfc::config::Section> entries = s.sections("bodies");
    if (entries.size() > kMaxObstacles) {
      throw s.error("bodies", std::to_string(entries.size()) + " bodies: at most " + std::to_string(kMaxObstacles));
    }
    for (const auto& b : entries) {
      ObstacleBodyConfig body;
      body.topic = b.text("topic");
      if (body.topic.rfind("rt/", 0) != 0) throw b.error("topic", "must start with rt/ (ROS 2 topic mapping)");
      if (!vehicle_topic.empty() && body.topic == vehicle_topic) {
        throw b.error("topic", "'" + body.topic + "' is the vehicle's own pose topic (dds.mocap.topic)");
      }
      if (!topics.insert(body.topic).second) throw b.error("topic", "'" + body.topic + "' is another body's topic too");
      auto& o = body.shape;
      o.id = static_cast<std::uint32_t>(b.integer("id", Range{0, 4294967295.0}));
      if (!ids.insert(o.id).second) throw b.error("id", std::to_string(o.id) + " is another body's id too");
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
  if (c.source == ObstacleSource::Bodies && c.bodies.empty()) {
    throw s.error("source", "bodies, but dds.obstacles.bodies lists none");
  }
  return c;
}

struct ObstacleInput::BodyReader {
  BodyReader(Participant& p, const std::string& topic) : reader(p, topic, QosClass::Stream) {
    // Room for long frame ids, so a reused sample's string does not grow while flying.
    msg.header().frame_id().reserve(64);
    reader.get()->get_statuscondition().set_enabled_statuses(fdds::StatusMask::data_available());
  }
  Reader<geometry_msgs::msg::PoseStampedPubSubType> reader;
  geometry_msgs::msg::PoseStamped msg;
};

ObstacleInput::ObstacleInput(Participant& p, Participant& mocap_p, const std::string& array_topic,
                             const ObstacleInputConfig& cfg,
                             const mocap::MocapConfig& body_filter)
    : cfg_(cfg),
      merge_(body_shapes(cfg), body_filter, static_cast<std::int64_t>(cfg.body_timeout_ms * 1e6)) {
  if (cfg_.reads_array()) {
    array_reader_ = std::make_unique<Reader<lfc_msgs::msg::ObstacleArrayPubSubType>>(p, array_topic, QosClass::Stream);
    array_reader_->get()->get_statuscondition().set_enabled_statuses(fdds::StatusMask::data_available());
    array_msg_.obstacles().reserve(kMaxObstacles);
  }
  if (cfg_.reads_bodies()) {
    for (const auto& b : cfg_.bodies) body_readers_.push_back(std::make_unique<BodyReader>(mocap_p, b.topic));
  }
}

ObstacleInput::~ObstacleInput() = default;

void ObstacleInput::attach(fdds::WaitSet& ws) {
  if (array_reader_) ws.attach_condition(array_reader_->get()->get_statuscondition());
  for (auto& b : body_readers_) ws.attach_condition(b->reader.get()->get_statuscondition());
}

void ObstacleInput::detach(fdds::WaitSet& ws) {
  if (array_reader_) ws.detach_condition(array_reader_->get()->get_statuscondition());
  for (auto& b : body_readers_) ws.detach_condition(b->reader.get()->get_statuscondition());
}

int ObstacleInput::matched_array_writers() const noexcept {
  return array_reader_ ? array_reader_->status().matched.load() : 0;
}

int ObstacleInput::matched_body_writers(std::size_t i) const noexcept {
  return i < body_readers_.size() ? body_readers_[i]->reader.status().matched.load() : 0;
}

ObstacleInput::PollResult ObstacleInput::poll(ObstacleSet& out, std::int64_t now_mono_ns) noexcept {
  PollResult r;
  fdds::SampleInfo info;
  if (array_reader_) {
    while (array_reader_->take(array_msg_, info)) {
      if (const char* why = obstacles_from_msg(array_msg_, scratch_)) {
        last_error_ = why;
        ++rejected_arrays_;
        r.array_rejected = true;
        continue;
      }
      merge_.set_array(scratch_);
      ++accepted_arrays_;
      r.changed = true;
    }
  }
  for (std::size_t i = 0; i < body_readers_.size(); ++i) {
    BodyReader& b = *body_readers_[i];
    while (b.reader.take(b.msg, info)) {
      const mocap::RawPose raw = raw_pose_from_msg(b.msg, lfc::mono_now_ns(), lfc::realtime_now_ns());
      if (merge_.body(i).add(raw) == mocap::MocapVerdict::Accepted) r.changed = true;
    }
  }
  r.bodies = merge_.update(now_mono_ns);
  r.changed = r.changed || r.bodies.any();
  merge_.merge(out);
  return r;
}

}  // namespace lfc::dds
