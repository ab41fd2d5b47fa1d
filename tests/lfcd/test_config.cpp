// The daemon's own configuration sections: defaults, and the exact error of each bad value.
#include "lfc/lfcd/config.hpp"

#include <gtest/gtest.h>

#include "../common/key_table.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

namespace lfc::lfcd {
namespace {

using config::ConfigError;
using config::Section;

template <typename F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "no error";
}

Section doc(const std::string& text) { return Section::load_string(text, "lfcd.yaml"); }

TEST(LfcdConfig, FlightDefaultsAreTheFieldNumbers) {
  const auto c = flight_config_from_section(doc("{}"));
  EXPECT_DOUBLE_EQ(c.mocap_stale_ms, 100.0);
  EXPECT_DOUBLE_EQ(c.mocap_lost_ms, 500.0);
  EXPECT_DOUBLE_EQ(c.mocap_min_rate_hz, 80.0);
  EXPECT_DOUBLE_EQ(c.mocap_max_rate_hz, 120.0);
  EXPECT_EQ(c.esc_failure_action, flight::EscFailureAction::kLand);
}

TEST(LfcdConfig, FlightReadsEveryKey) {
  const auto c = flight_config_from_section(doc(
      "mocap_stale_ms: 80\nmocap_lost_ms: 400\nmocap_min_rate_hz: 90\nmocap_max_rate_hz: 110\n"
      "takeoff_height_m: 1.0\ntakeoff_tolerance_m: 0.1\nland_speed_mps: 0.2\nlanded_height_m: 0.1\n"
      "landed_speed_mps: 0.2\nlanded_time_s: 1\nblind_descent_speed_mps: 0.25\nblind_landing_margin_s: 3\n"
      "esc_failure_action: stop\ndeadline_miss_limit: 3\ndeadline_window_s: 2\n"
      "geofence: {min_m: [-2, -2, -0.2], max_m: [2, 2, 2], hold_s: 1}\n"));
  EXPECT_DOUBLE_EQ(c.mocap_stale_ms, 80.0);
  EXPECT_EQ(c.esc_failure_action, flight::EscFailureAction::kStop);
  EXPECT_EQ(c.deadline_miss_limit, 3u);
  EXPECT_DOUBLE_EQ(c.geofence_max_W_m.z(), 2.0);
  EXPECT_DOUBLE_EQ(c.geofence_hold_s, 1.0);
}

TEST(LfcdConfig, FlightErrors) {
  EXPECT_EQ(error_of([] { flight_config_from_section(doc("mocap_stale_ms: 0")); }),
            "lfcd.yaml:1: mocap_stale_ms: 0 is out of range [1, 10000]");
  EXPECT_EQ(error_of([] { flight_config_from_section(doc("mocap_stale_ms: 200\nmocap_lost_ms: 150")); }),
            "lfcd.yaml:2: mocap_lost_ms: must be greater than mocap_stale_ms (200)");
  EXPECT_EQ(error_of([] { flight_config_from_section(doc("esc_failure_action: hover")); }),
            "lfcd.yaml:1: esc_failure_action: 'hover' is not one of: land, stop");
  EXPECT_EQ(error_of([] { flight_config_from_section(doc("geofence: {min_m: [0, 0, 0], max_m: [1, -1, 1]}")); }),
            "lfcd.yaml:1: geofence.max_m: axis y: max must be greater than min");
  EXPECT_EQ(error_of([] { flight_config_from_section(doc("geofence: {min_m: [0, 0], max_m: [1, 1, 1]}")); }),
            "lfcd.yaml:1: geofence.min_m: expected 3 numbers, got 2");
  EXPECT_EQ(error_of([] { flight_config_from_section(doc("takeof_height_m: 1")); }),
            "lfcd.yaml:1: takeof_height_m: unknown key");
  EXPECT_EQ(error_of([] { flight_config_from_section(doc("land_speed_mps: .nan")); }),
            "lfcd.yaml:1: land_speed_mps: '.nan' is not a finite number");
}

TEST(LfcdConfig, DescentTakesTheVehicleMass) {
  const Section section = doc("blind_descent_speed_mps: 0.2\nblind_descent: {speed_gain_per_s: 3}");
  const auto c = descent_config_from_section(section, flight_config_from_section(section), 0.249);
  EXPECT_DOUBLE_EQ(c.mass_kg, 0.249);
  EXPECT_DOUBLE_EQ(c.descent_speed_mps, 0.2);
  EXPECT_DOUBLE_EQ(c.speed_gain_per_s, 3.0);
  EXPECT_EQ(error_of([] { descent_config_from_section(doc("blind_descent: {min_thrust_ratio: 1.2}"), {}, 1.0); }),
            "lfcd.yaml:1: blind_descent.min_thrust_ratio: 1.2 is out of range [0.5, 0.99]");
}

TEST(LfcdConfig, FlightAndCanIntegerKeysComeFromTheirTables) {
  const test::KeyValues flight_keys = {{"deadline_miss_limit", 7}, {"deadline_land_windows", 5}};
  const test::KeyValues can_keys = {{"command_priority", 7}, {"esc_max_error_increase", 50}};
  test::expect_members(flight_config_from_section(doc(test::yaml_lines(flight_keys))), flight::Config::integer_keys(),
                       flight_keys);
  test::expect_members(can_config_from_section(doc(test::yaml_lines(can_keys))), CanConfig::integer_keys(), can_keys);
  test::expect_loading_refuses_each_key(flight::Config::integer_keys(), [](const std::string& k, const std::string& v) {
    (void)flight_config_from_section(doc(k + ": " + v));
  });
  test::expect_loading_refuses_each_key(CanConfig::integer_keys(), [](const std::string& k, const std::string& v) {
    (void)can_config_from_section(doc(k + ": " + v));
  });
}

TEST(LfcdConfig, DescentReadsEveryKeyOfItsTable) {
  const test::KeyValues want = {{"speed_gain_per_s", 4}, {"min_thrust_ratio", 0.7}, {"max_thrust_ratio", 1.2}};
  const auto c = descent_config_from_section(doc("blind_descent: " + test::yaml_flow(want)), {}, 0.3);
  test::expect_members(c, flight::LevelDescent::Config::number_keys(), want);
  EXPECT_DOUBLE_EQ(c.descent_speed_mps, flight::Config{}.blind_descent_speed_mps);
  test::expect_loading_refuses_each_key(
      flight::LevelDescent::Config::number_keys(),
      [](const std::string& k, const std::string& v) {
        (void)descent_config_from_section(doc("blind_descent: {" + k + ": " + v + "}"), {}, 0.3);
      },
      "blind_descent.");
}

TEST(LfcdConfig, ReferenceReadsEveryKeyOfItsTable) {
  const test::KeyValues want = {{"takeoff_speed_mps", 0.8}, {"yaw_rad", 1.5}, {"hover_filter_s", 2}};
  test::expect_members(reference_config_from_section(doc(test::yaml_lines(want))), ReferenceConfig::number_keys(), want);
  test::expect_loading_refuses_each_key(ReferenceConfig::number_keys(), [](const std::string& k, const std::string& v) {
    (void)reference_config_from_section(doc(k + ": " + v));
  });
  EXPECT_EQ(error_of([] { reference_config_from_section(doc("yaw: 1")); }), "lfcd.yaml:1: yaw: unknown key");
}

TEST(LfcdConfig, CanDefaultsAndErrors) {
  const auto c = can_config_from_section(doc("interface: can0\nesc_node_ids: [30, 31, 32, 33]"));
  EXPECT_EQ(c.interface, "can0");
  EXPECT_EQ(c.esc_node_ids.size(), 4u);
  EXPECT_EQ(c.esc_node_ids[3], 33);
  EXPECT_DOUBLE_EQ(c.esc_status_timeout_ms, 1200.0);
  EXPECT_EQ(error_of([] { can_config_from_section(doc("node_id: 128")); }),
            "lfcd.yaml:1: node_id: 128 is out of range [1, 127]");
  EXPECT_EQ(error_of([] { can_config_from_section(doc("esc_node_ids: [20, 21, 20]")); }),
            "lfcd.yaml:1: esc_node_ids: node ID 20 appears twice");
  EXPECT_EQ(error_of([] { can_config_from_section(doc("esc_node_ids: [10, 21]")); }),
            "lfcd.yaml:1: esc_node_ids: node ID 10 is also node_id or fc_node_id");
  EXPECT_EQ(error_of([] { can_config_from_section(doc("esc_node_ids: []")); }),
            "lfcd.yaml:1: esc_node_ids: expected 1 to 8 node IDs");
  EXPECT_EQ(error_of([] { can_config_from_section(doc("interface: a_very_long_interface_name")); }),
            "lfcd.yaml:1: interface: CAN interface 'a_very_long_interface_name' is neither a network interface name "
            "(1-15 characters, no ':', '/' or blank) nor mcast:B (B = 0..255)");
  EXPECT_EQ(error_of([] { can_config_from_section(doc("idle_command: 0.5")); }),
            "lfcd.yaml:1: idle_command: 0.5 is out of range [0, 0.3]");
}

TEST(LfcdConfig, LoggingDefaultsAndErrors) {
  const LoggingConfig d = logging_config_from_section(doc("{}"));
  EXPECT_TRUE(d.enabled);
  EXPECT_EQ(d.folder, "/var/log/lfc");
  EXPECT_EQ(d.pre_arm_s, 5.0);
  EXPECT_EQ(d.post_disarm_s, 5.0);
  EXPECT_TRUE(d.rotate);
  const LoggingConfig c = logging_config_from_section(
      doc("enabled: false\nfolder: /tmp/x\npre_arm_s: 2\npost_disarm_s: 3\nmax_file_mb: 10\nrotate: false\n"
          "keep_files: 4\nmin_free_mb: 50"));
  EXPECT_FALSE(c.enabled);
  EXPECT_EQ(c.folder, "/tmp/x");
  EXPECT_EQ(c.pre_arm_s, 2.0);
  EXPECT_EQ(c.post_disarm_s, 3.0);
  EXPECT_EQ(c.max_file_mb, 10.0);
  EXPECT_FALSE(c.rotate);
  EXPECT_EQ(c.keep_files, 4.0);
  EXPECT_EQ(c.min_free_mb, 50.0);
  EXPECT_EQ(error_of([] { logging_config_from_section(doc("pre_arm_s: 601")); }),
            "lfcd.yaml:1: pre_arm_s: 601 is out of range [0, 600]");
  EXPECT_EQ(error_of([] { logging_config_from_section(doc("max_file_mb: 0")); }),
            "lfcd.yaml:1: max_file_mb: 0 is out of range [1, 1e+06]");
  EXPECT_EQ(error_of([] { logging_config_from_section(doc("keep_files: 2.5")); }),
            "lfcd.yaml:1: keep_files: must be an integer");
  EXPECT_EQ(error_of([] { logging_config_from_section(doc("folder: \"\"")); }),
            "lfcd.yaml:1: folder: must name a folder (logging.enabled: false turns the log off)");
  EXPECT_EQ(error_of([] { logging_config_from_section(doc("rotate: maybe")); }),
            "lfcd.yaml:1: rotate: 'maybe' is not one of: true, false");
  EXPECT_EQ(error_of([] { logging_config_from_section(doc("foldr: /tmp")); }), "lfcd.yaml:1: foldr: unknown key");
}

TEST(LfcdConfig, CanInterfaceMayBeAUdpMulticastBus) {
  const auto d = can_config_from_section(doc("{}"));
  EXPECT_EQ(d.interface, "vcan0");
  EXPECT_EQ(d.mcast.interface_address, "127.0.0.1");
  EXPECT_EQ(d.mcast.ttl, 0);
  const auto c = can_config_from_section(doc("interface: mcast:7\nmcast_interface: 10.77.0.3\nmcast_ttl: 1"));
  EXPECT_EQ(c.interface, "mcast:7");
  EXPECT_EQ(c.mcast.interface_address, "10.77.0.3");
  EXPECT_EQ(c.mcast.ttl, 1);
  EXPECT_EQ(error_of([] { can_config_from_section(doc("interface: mcast:256")); }),
            "lfcd.yaml:1: interface: CAN interface 'mcast:256': '256' is not a DroneCAN UDP bus number 0..255 "
            "(mcast:B is multicast group 239.65.82.B)");
  EXPECT_EQ(error_of([] { can_config_from_section(doc("interface: mcast:one")); }),
            "lfcd.yaml:1: interface: CAN interface 'mcast:one': 'one' is not a DroneCAN UDP bus number 0..255 "
            "(mcast:B is multicast group 239.65.82.B)");
  EXPECT_EQ(error_of([] { can_config_from_section(doc("mcast_interface: lo")); }),
            "lfcd.yaml:1: mcast_interface: multicast interface address 'lo' is not a dotted IPv4 address (e.g. 127.0.0.1)");
  EXPECT_EQ(error_of([] { can_config_from_section(doc("mcast_interface: 239.65.82.0")); }),
            "lfcd.yaml:1: mcast_interface: multicast interface address 239.65.82.0 is a multicast group: name the "
            "address of the interface to send on (e.g. 127.0.0.1)");
  EXPECT_EQ(error_of([] { can_config_from_section(doc("mcast_ttl: 256")); }),
            "lfcd.yaml:1: mcast_ttl: 256 is out of range [0, 255]");
}

TEST(LfcdConfig, TelemetryErrors) {
  EXPECT_DOUBLE_EQ(telemetry_config_from_section(doc("rate_hz: 50")).rate_hz, 50.0);
  EXPECT_EQ(error_of([] { telemetry_config_from_section(doc("rate_hz: 0")); }),
            "lfcd.yaml:1: rate_hz: 0 is out of range [0.1, 200]");
}

// Each section's number keys are read through its one (key, range) table: a value past a key's
// bound is refused at that key with the table's range, and an in-range value lands in its member.
template <typename T, std::size_t N, typename Load>
void check_table(const std::array<config::NumberKey<T>, N>& keys, Load load) {
  // T() (value-initialized), not T{}: GCC 12 at -O3 reports a false -Wmaybe-uninitialized on the
  // aggregate-initialized CanConfig's strings when it is destroyed.
  const T defaults = T();
  for (const auto& k : keys) {
    const double above = k.range.max + std::max(1.0, std::abs(k.range.max));  // still distinct when printed
    EXPECT_EQ(error_of([&] { (void)load(doc(std::string(k.key) + ": " + config::format_number(above))); }),
              "lfcd.yaml:1: " + std::string(k.key) + ": " + config::format_number(above) + " is out of range " +
                  k.range.text());
    // 1 % off the default: inside the range, and clear of the keys' cross rules.
    const double fallback = defaults.*k.field;
    const double inside = fallback != 0.0 ? 1.01 * fallback : k.range.min + 0.5 * (std::min(k.range.max, k.range.min + 1.0) - k.range.min);
    const T c = load(doc(std::string(k.key) + ": " + config::format_number(inside)));
    EXPECT_NEAR(c.*k.field, inside, 1e-6 * (1.0 + inside)) << k.key;
  }
}

TEST(LfcdConfig, FlightCanAndTelemetryNumberKeysComeFromTheirTables) {
  check_table(CanConfig::number_keys(), [](const Section& s) { return can_config_from_section(s); });
  check_table(TelemetryConfig::number_keys(), [](const Section& s) { return telemetry_config_from_section(s); });
  check_table(flight::Config::number_keys(), [](const Section& s) { return flight_config_from_section(s); });
}

}  // namespace
}  // namespace lfc::lfcd
