#include "lfc/lfcd/config.hpp"

#include "lfc/can/bus_config.hpp"

#include <stdexcept>

namespace lfc::lfcd {

namespace {

using config::Range;
using config::Section;

constexpr Range kPositive{1e-9, 1e9};

Eigen::Vector3d vec3(const std::array<double, 3>& a) { return {a[0], a[1], a[2]}; }

std::uint8_t node_id(const Section& s, const std::string& key, std::int64_t fallback) {
  return static_cast<std::uint8_t>(s.integer(key, fallback, Range{1, 127}));
}

}  // namespace

const char* to_string(OutputMode m) noexcept {
  return m == OutputMode::kMotors ? "motors" : "attitude";
}

const char* to_string(CanBackend b) noexcept { return b == CanBackend::kMemory ? "memory" : "socketcan"; }

CanBackend parse_can_backend(const std::string& text) {
  if (text == "socketcan") return CanBackend::kSocketCan;
  if (text == "memory") return CanBackend::kMemory;
  throw std::invalid_argument("CAN backend '" + text + "' is not one of: socketcan, memory");
}

namespace {
/// `key`'s value must be above `other`'s (or equal, with or_equal): else an error naming both.
void require_above(const Section& s, const char* key, double value, const char* other, double other_value,
                   bool or_equal = false) {
  if (or_equal ? value >= other_value : value > other_value) return;
  throw s.error(key, std::string(or_equal ? "must be at least " : "must be greater than ") + other + " (" +
                         std::to_string(static_cast<int>(other_value)) + ")");
}
}  // namespace

flight::Config flight_config_from_section(const Section& s) {
  flight::Config c;
  config::read_numbers(s, c, flight::Config::number_keys());
  require_above(s, "mocap_lost_ms", c.mocap_lost_ms, "mocap_stale_ms", c.mocap_stale_ms);
  if (c.mocap_max_rate_hz <= c.mocap_min_rate_hz) {
    throw s.error("mocap_max_rate_hz", "must be greater than mocap_min_rate_hz");
  }
  c.esc_failure_action = s.choice("esc_failure_action", "land", {"land", "stop"}) == "stop"
                             ? flight::EscFailureAction::kStop
                             : flight::EscFailureAction::kLand;
  config::read_numbers(s, c, flight::Config::integer_keys());
  require_above(s, "ahrs_land_ms", c.ahrs_land_ms, "ahrs_hold_ms", c.ahrs_hold_ms);
  require_above(s, "fc_lost_ms", c.fc_lost_ms, "ahrs_land_ms", c.ahrs_land_ms, true);
  if (s.has("geofence")) {
    const Section g = s.section("geofence");
    c.geofence_min_W_m = vec3(g.numbers<3>("min_m", Range{-1000, 1000}));
    c.geofence_max_W_m = vec3(g.numbers<3>("max_m", Range{-1000, 1000}));
    for (int i = 0; i < 3; ++i) {
      if (c.geofence_max_W_m[i] <= c.geofence_min_W_m[i]) {
        throw g.error("max_m", std::string("axis ") + "xyz"[i] + ": max must be greater than min");
      }
    }
    c.geofence_hold_s = g.number("hold_s", c.geofence_hold_s, Range{0, 600});
    g.finish();
  }
  // blind_descent is read by descent_config_from_section; mark it used here.
  (void)s.has("blind_descent");
  s.finish();
  try {
    flight::StateMachine check(c);
  } catch (const std::invalid_argument& e) {
    throw config::ConfigError(s.file() + ": " + s.path() + ": " + e.what());
  }
  return c;
}

flight::LevelDescent::Config descent_config_from_section(const Section& flight_section, const flight::Config& flight,
                                                         double mass_kg) {
  flight::LevelDescent::Config c;
  c.mass_kg = mass_kg;
  c.descent_speed_mps = flight.blind_descent_speed_mps;
  if (flight_section.has("blind_descent")) {
    const Section d = flight_section.section("blind_descent");
    config::read_numbers(d, c, flight::LevelDescent::Config::number_keys());
    d.finish();
  }
  return c;
}

const std::array<config::NumberKey<CanConfig>, 4>& CanConfig::number_keys() {
  static const std::array<config::NumberKey<CanConfig>, 4> keys{{
      {"ahrs_timeout_ms", &CanConfig::ahrs_timeout_ms, Range{5, 5000}},
      {"node_offline_ms", &CanConfig::node_offline_ms, Range{100, 60000}},
      {"esc_status_timeout_ms", &CanConfig::esc_status_timeout_ms, Range{50, 60000}},
      {"idle_command", &CanConfig::idle_command, Range{0, 0.3}},
  }};
  return keys;
}

const std::array<config::IntegerKey<CanConfig>, 2>& CanConfig::integer_keys() {
  static const std::array<config::IntegerKey<CanConfig>, 2> keys{{
      config::integer_key<&CanConfig::command_priority>("command_priority", Range{0, 31}),
      config::integer_key<&CanConfig::esc_max_error_increase>("esc_max_error_increase", Range{0, 1e6}),
  }};
  return keys;
}

const std::array<config::NumberKey<TelemetryConfig>, 2>& TelemetryConfig::number_keys() {
  static const std::array<config::NumberKey<TelemetryConfig>, 2> keys{{
      {"rate_hz", &TelemetryConfig::rate_hz, Range{0.1, 200}},
      {"stats_log_period_s", &TelemetryConfig::stats_log_period_s, kPositive},
  }};
  return keys;
}

CanConfig can_config_from_section(const Section& s) {
  CanConfig c;
  c.backend = parse_can_backend(s.choice("backend", "socketcan", {"socketcan", "memory"}));
  const can::BusConfig bus = can::bus_config_from_section(s, {c.interface, c.mcast});
  c.interface = bus.interface;
  c.mcast = bus.mcast;
  c.node_id = node_id(s, "node_id", c.node_id);
  c.fc_node_id = node_id(s, "fc_node_id", c.fc_node_id);
  if (s.has("esc_node_ids")) {
    const auto ids = s.number_list("esc_node_ids", 0, Range{1, 127});
    if (ids.empty() || ids.size() > 8) throw s.error("esc_node_ids", "expected 1 to 8 node IDs");
    c.esc_node_ids.clear();
    for (double v : ids) {
      if (static_cast<double>(static_cast<int>(v)) != v) throw s.error("esc_node_ids", "node IDs are integers");
      c.esc_node_ids.push_back(static_cast<std::uint8_t>(v));
    }
  }
  for (std::size_t i = 0; i < c.esc_node_ids.size(); ++i) {
    const auto id = c.esc_node_ids[i];
    if (id == c.node_id || id == c.fc_node_id) {
      throw s.error("esc_node_ids", "node ID " + std::to_string(id) + " is also node_id or fc_node_id");
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (c.esc_node_ids[j] == id) throw s.error("esc_node_ids", "node ID " + std::to_string(id) + " appears twice");
    }
  }
  if (c.node_id == c.fc_node_id) throw s.error("fc_node_id", "must differ from node_id");
  config::read_numbers(s, c, CanConfig::number_keys());
  config::read_numbers(s, c, CanConfig::integer_keys());
  s.finish();
  return c;
}

TelemetryConfig telemetry_config_from_section(const Section& s) {
  TelemetryConfig c;
  config::read_numbers(s, c, TelemetryConfig::number_keys());
  c.trajectory_file = s.text("trajectory_file", "");
  c.stage_stamps_file = s.text("stage_stamps_file", "");
  s.finish();
  return c;
}

const std::array<config::NumberKey<LoggingConfig>, 5>& LoggingConfig::number_keys() {
  static const std::array<config::NumberKey<LoggingConfig>, 5> keys{{
      {"pre_arm_s", &LoggingConfig::pre_arm_s, Range{0, 600}},
      {"post_disarm_s", &LoggingConfig::post_disarm_s, Range{0, 600}},
      {"max_file_mb", &LoggingConfig::max_file_mb, Range{1, 1e6}},
      {"keep_files", &LoggingConfig::keep_files, Range{0, 1e6}},
      {"min_free_mb", &LoggingConfig::min_free_mb, Range{0, 1e6}},
  }};
  return keys;
}

const std::array<config::NumberKey<ReferenceConfig>, 3>& ReferenceConfig::number_keys() {
  static const std::array<config::NumberKey<ReferenceConfig>, 3> keys{{
      {"takeoff_speed_mps", &ReferenceConfig::takeoff_speed_mps, Range{0.05, 3}},
      {"yaw_rad", &ReferenceConfig::yaw_rad, Range{-3.15, 3.15}},
      {"hover_filter_s", &ReferenceConfig::hover_filter_s, Range{0.05, 30}},
  }};
  return keys;
}

LoggingConfig logging_config_from_section(const Section& s) {
  LoggingConfig c;
  c.enabled = s.choice("enabled", "true", {"true", "false"}) == "true";
  c.folder = s.text("folder", c.folder);
  if (c.folder.empty()) throw s.error("folder", "must name a folder (logging.enabled: false turns the log off)");
  config::read_numbers(s, c, LoggingConfig::number_keys());
  if (c.keep_files != static_cast<double>(static_cast<long>(c.keep_files))) throw s.error("keep_files", "must be an integer");
  c.rotate = s.choice("rotate", "true", {"true", "false"}) == "true";
  s.finish();
  return c;
}

ReferenceConfig reference_config_from_section(const Section& s) {
  ReferenceConfig c;
  config::read_numbers(s, c, ReferenceConfig::number_keys());
  s.finish();
  return c;
}

}  // namespace lfc::lfcd
