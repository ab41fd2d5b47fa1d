#include "lfc/dds/config.hpp"

#include "lfc/common/vehicle_name.hpp"
#include "lfc/dds/security.hpp"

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

void DdsConfig::put_under_vehicle(const Section& root, const std::string& name) {
  if (!valid_vehicle_name(name)) {
    throw root.section("fleet").error("name", "'" + name +
                                                  "' is not a topic namespace: " + kVehicleNameRule);
  }
  if (topics.odom != "rt/lfc/odom") {  // only a dds: section can have changed it
    throw root.section("dds").error("topic_prefix",
                                    "is set by fleet.name (rt/" + name + "/lfc); leave it rt/lfc or remove it");
  }
  const std::string mocap_topic = topics.mocap_pose;
  topics = TopicNames::with_prefix(vehicle_topic_prefix(name));
  topics.mocap_pose = mocap_topic;
}

std::string default_qos_file() { return config::data_dir() + "/qos/lfc_qos.xml"; }

DdsConfig DdsConfig::defaults() {
  DdsConfig c;
  c.qos_file = default_qos_file();
  return c;
}

DdsConfig DdsConfig::from_section(const Section& dds) {
  DdsConfig c = defaults();
  c.domain_id = static_cast<int>(dds.integer("domain_id", 0, Range{0, 232}));
  if (dds.has("qos_file")) {
    std::filesystem::path p = dds.text("qos_file");
    if (p.is_relative()) {
      const std::filesystem::path beside = std::filesystem::path(dds.file()).parent_path() / p;
      const std::filesystem::path installed = std::filesystem::path(config::data_dir()) / p;
      p = std::filesystem::exists(beside) ? beside : installed;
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
    c.mocap = mocap::config_from_section(m);
    m.finish();
  }
  if (dds.has("obstacles")) {
    const Section obs = dds.section("obstacles");
    c.obstacles = obstacle_input_config_from_section(obs, c.topics.mocap_pose);
    // A body is tracked at the mocap's rate: a timeout within two periods would drop it between
    // two ordinary poses.
    const double two_periods_ms = 2000.0 / c.mocap.rate_nominal_hz;
    if (obs.has("body_timeout_ms") && c.obstacles.body_timeout_ms < two_periods_ms) {
      throw obs.error("body_timeout_ms", "must be at least two mocap periods (" + lfc::config::format_number(two_periods_ms) +
                                             " ms at dds.mocap.rate_nominal_hz " +
                                             lfc::config::format_number(c.mocap.rate_nominal_hz) + ")");
    }
    obs.finish();
  }
  if (dds.has("commands")) {
    const Section cmd = dds.section("commands");
    c.command_limits = command::command_limits_from_section(cmd);
    cmd.finish();
  }
  if (dds.has("security")) {
    const Section sec = dds.section("security");
    std::filesystem::path p = sec.text("enclave");
    if (p.empty()) throw sec.error("enclave", "is empty (leave dds.security out to run unauthenticated)");
    if (p.is_relative()) p = std::filesystem::path(dds.file()).parent_path() / p;
    try {
      c.enclave = load_enclave(p.string()).dir;
    } catch (const SecurityError& e) {
      throw sec.error("enclave", std::string("refused: ") + e.what());
    }
    // Where the vehicle's pose and the obstacle bodies come from: the secure participant
    // (protected: only the keystore's mocap enclave) or a second, unauthenticated participant
    // (open: any mocap driver on the network, as the keystore's --mocap open allows).
    c.mocap_open = sec.choice("mocap", "protected", {"protected", "open"}) == "open";
    sec.finish();
  }
  dds.finish();
  return c;
}

}  // namespace lfc::dds
