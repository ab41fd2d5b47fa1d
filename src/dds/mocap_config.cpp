#include "lfc/dds/config.hpp"

#include <filesystem>
#include <stdexcept>

namespace lfc::dds {

using lfc::config::Range;
using lfc::config::Section;

TopicNames TopicNames::with_prefix(const std::string& prefix) {
  TopicNames t;
  t.obstacles = prefix + "/obstacles";
  t.command = prefix + "/command";
  t.command_ack = prefix + "/command_ack";
  t.odom = prefix + "/odom";
  t.pose = prefix + "/pose";
  t.reference = prefix + "/reference";
  t.setpoint = prefix + "/setpoint";
  t.mode = prefix + "/mode";
  t.health = prefix + "/health";
  return t;
}

std::string default_qos_file() { return LFC_QOS_DEFAULT_FILE; }

DdsConfig DdsConfig::defaults() {
  DdsConfig c;
  c.qos_file = default_qos_file();
  return c;
}

MocapConfig mocap_config_from_section(const Section& s) {
  MocapConfig c;
  const std::string frame = s.choice("input_frame", "enu", {"enu", "ned"});
  c.input_frame = frame == "ned" ? InputFrame::Ned : InputFrame::Enu;
  const std::string mode = s.choice("stamp_mode", "synced", {"synced", "estimate_offset", "receive_time"});
  c.stamp_mode = mode == "estimate_offset" ? StampMode::EstimateOffset
                 : mode == "receive_time"  ? StampMode::ReceiveTime
                                           : StampMode::Synced;
  c.assumed_latency_ms = s.number("assumed_latency_ms", c.assumed_latency_ms, Range{0, 500});
  c.offset_window_s = s.number("offset_window_s", c.offset_window_s, Range{0.1, 3600});
  c.max_age_ms = s.number("max_age_ms", c.max_age_ms, Range{1, 5000});
  c.max_future_ms = s.number("max_future_ms", c.max_future_ms, Range{0, 1000});
  c.max_speed_mps = s.number("max_speed_mps", c.max_speed_mps, Range{0.1, 100});
  c.max_jump_m = s.number("max_jump_m", c.max_jump_m, Range{0, 10});
  c.reacquire_after_ms = s.number("reacquire_after_ms", c.reacquire_after_ms, Range{1, 10000});
  c.latency_compensation = s.boolean("latency_compensation", c.latency_compensation);
  c.max_prediction_ms = s.number("max_prediction_ms", c.max_prediction_ms, Range{0, 500});
  c.kf_accel_sigma_mps2 = s.number("kf_accel_sigma_mps2", c.kf_accel_sigma_mps2, Range{0.01, 1000});
  c.kf_pos_sigma_m = s.number("kf_pos_sigma_m", c.kf_pos_sigma_m, Range{1e-6, 1});
  c.rate_nominal_hz = s.number("rate_nominal_hz", c.rate_nominal_hz, Range{1, 2000});
  c.rate_min_hz = s.number("rate_min_hz", c.rate_nominal_hz * 0.8, Range{0.1, 2000});
  c.rate_max_hz = s.number("rate_max_hz", c.rate_nominal_hz * 1.2, Range{0.1, 4000});
  c.rate_window_s = s.number("rate_window_s", c.rate_window_s, Range{0.1, 60});
  c.max_quat_norm_error = s.number("max_quat_norm_error", c.max_quat_norm_error, Range{0.001, 0.9});
  try {
    c.validate();
  } catch (const std::invalid_argument& e) {
    throw s.error("rate_min_hz", e.what());
  }
  return c;
}

DdsConfig DdsConfig::from_section(const Section& dds) {
  DdsConfig c = defaults();
  c.domain_id = static_cast<int>(dds.integer("domain_id", 0, Range{0, 232}));
  if (dds.has("qos_file")) {
    std::filesystem::path p = dds.text("qos_file");
    if (p.is_relative()) {
      const std::filesystem::path beside = std::filesystem::path(dds.file()).parent_path() / p;
      const std::filesystem::path in_tree = std::filesystem::path(LFC_SOURCE_DIR) / p;
      p = std::filesystem::exists(beside) ? beside : in_tree;
    }
    if (!std::filesystem::exists(p)) throw dds.error("qos_file", "no such file: " + p.string());
    c.qos_file = p.string();
  }
  c.topics = TopicNames::with_prefix(dds.text("topic_prefix", "rt/lfc"));
  if (c.topics.odom.rfind("rt/", 0) != 0) throw dds.error("topic_prefix", "must start with rt/ (ROS 2 topic mapping)");
  c.world_frame_id = dds.text("world_frame_id", c.world_frame_id);
  c.body_frame_id = dds.text("body_frame_id", c.body_frame_id);
  if (dds.has("mocap")) {
    const Section m = dds.section("mocap");
    c.topics.mocap_pose = m.text("topic", c.topics.mocap_pose);
    if (c.topics.mocap_pose.rfind("rt/", 0) != 0) throw m.error("topic", "must start with rt/ (ROS 2 topic mapping)");
    c.mocap = mocap_config_from_section(m);
    m.finish();
  }
  if (dds.has("obstacles")) {
    const Section obs = dds.section("obstacles");
    c.obstacles = obstacle_input_config_from_section(obs);
    obs.finish();
  }
  if (dds.has("commands")) {
    const Section cmd = dds.section("commands");
    c.command_limits = command_limits_from_section(cmd);
    cmd.finish();
  }
  dds.finish();
  return c;
}

}  // namespace lfc::dds
