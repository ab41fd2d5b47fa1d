#pragma once
// lfcd's own configuration sections (flight, can, telemetry) of config/lfcd.yaml; the whole
// file is lfc/lfcd/daemon_config.hpp. config/lfcd.yaml documents every key with its unit.
//
// A bad file ends in lfc::config::ConfigError "file:line: key.path: reason" (unknown keys are
// errors too); lfcd prints it and exits with status 2. Not RT-safe (allocates, throws).

#include "lfc/can/bus_name.hpp"
#include "lfc/common/config.hpp"
#include "lfc/flight/level_descent.hpp"
#include "lfc/flight/state_machine.hpp"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace lfc::lfcd {

/// What the CAN interface thread sends.
enum class OutputMode : std::uint8_t {
  kAttitude,  ///< lfc.AttitudeSetpoint to the flight controller's onboard attitude loop
  kMotors,    ///< lfcd runs the attitude loop itself on ahrs.Solution, sends esc.RawCommand
};
const char* to_string(OutputMode m) noexcept;

/// What carries lfcd's CAN traffic (can.backend).
enum class CanBackend : std::uint8_t {
  kSocketCan,  ///< can.interface: a raw SocketCAN socket (can0, vcan0: the shipped path, the
               ///< default) or the DroneCAN UDP multicast bus mcast:B (lfc/can/bus_name.hpp)
  kMemory,     ///< lfc::can::MemoryBus to an in-process listener: benchmark mode on a kernel
               ///< without CAN only (docs/benchmarks.md); no vehicle is reachable
};
const char* to_string(CanBackend b) noexcept;
/// "socketcan" / "memory"; throws std::invalid_argument naming the allowed values.
CanBackend parse_can_backend(const std::string& text);

struct CanConfig {
  CanBackend backend = CanBackend::kSocketCan;
  std::string interface = "vcan0";     ///< can0 | vcan0 (SocketCAN) | mcast:B (UDP multicast, B = 0..255)
  can::MulticastOptions mcast;         ///< mcast:B only: can.mcast_interface, can.mcast_ttl
  std::uint8_t node_id = 100;          ///< lfcd's own DroneCAN node ID (1..127)
  std::uint8_t fc_node_id = 10;        ///< flight controller: ahrs.Solution, attitude loop
  std::vector<std::uint8_t> esc_node_ids{20, 21, 22, 23};  ///< ESC i is esc_index i
  std::uint8_t command_priority = 0;   ///< 0 = highest (PX4 sends RawCommand at 0)
  double ahrs_timeout_ms = 100.0;      ///< ahrs.Solution older than this: attitude offline
  double node_offline_ms = 3000.0;     ///< NodeStatus silence: node offline (DroneCAN spec)
  double esc_status_timeout_ms = 1200.0;  ///< esc.Status older than this: ESC offline (PX4)
  std::uint32_t esc_max_error_increase = 10;  ///< error_count growth per second above: unhealthy
  double idle_command = 0.05;          ///< motor command fraction [0, 1] while ARMED on the ground

  /// The number keys of the can section with their ranges (loading uses these tables).
  static const std::array<config::NumberKey<CanConfig>, 4>& number_keys();
  static const std::array<config::IntegerKey<CanConfig>, 2>& integer_keys();
};

struct TelemetryConfig {
  double rate_hz = 20.0;        ///< odom, reference, setpoint, mode, health publication rate
  double stats_log_period_s = 10.0;  ///< a one-line thread statistics log every so often
  /// "" = none; else a CSV in lfc-scenario's trajectory.csv format (scripts/plot-scenario
  /// draws it), one row per telemetry tick while the vehicle is armed.
  std::string trajectory_file;
  /// "" = off; else a text file of per-stage stamps for every mocap sample that drove a CAN
  /// command (lfc-bench's stage B reads it; format in threads/can_interface/stage_stamps.hpp).
  std::string stage_stamps_file;

  /// The number keys of the telemetry section with their ranges (loading uses this one table).
  static const std::array<config::NumberKey<TelemetryConfig>, 2>& number_keys();
};

/// The onboard flight log (src/lfcd/logger/flight_logger.hpp): one MCAP per flight, from
/// pre_arm_s before arming to post_disarm_s after disarming.
struct LoggingConfig {
  bool enabled = true;
  std::string folder = "/var/log/lfc";  ///< created when missing; a relative path is the daemon's cwd's
  double pre_arm_s = 5.0;       ///< kept in memory while disarmed, written when the vehicle arms
  double post_disarm_s = 5.0;   ///< logged on after disarming (a re-arm meanwhile continues the file)
  double max_file_mb = 1024.0;  ///< a file reaching it is closed: rotate: next part, else logging stops
  bool rotate = true;
  double keep_files = 100;      ///< retention: the oldest flight logs beyond this many are deleted (0: keep all)
  double min_free_mb = 200;     ///< free space under this: no new file, logging stops with a warning

  /// The number keys of the logging section with their ranges (loading uses this one table).
  static const std::array<config::NumberKey<LoggingConfig>, 5>& number_keys();
};

struct ReferenceConfig {
  double takeoff_speed_mps = 0.5;  ///< climb rate of the TAKEOFF reference
  double yaw_rad = 0.0;            ///< heading held in every state (ENU, from +x)
  double hover_filter_s = 1.0;     ///< time constant of the hover-thrust estimate

  /// The number keys of the reference section with their ranges (loading uses this one table).
  static const std::array<config::NumberKey<ReferenceConfig>, 3>& number_keys();
};

/// Parsers of the daemon's own sections (each calls finish() on its section).
flight::Config flight_config_from_section(const config::Section& s);
/// The flight section's blind_descent keys; the sink rate is `flight`'s blind_descent_speed_mps.
flight::LevelDescent::Config descent_config_from_section(const config::Section& s, const flight::Config& flight,
                                                         double mass_kg);
CanConfig can_config_from_section(const config::Section& s);
TelemetryConfig telemetry_config_from_section(const config::Section& s);
LoggingConfig logging_config_from_section(const config::Section& s);
ReferenceConfig reference_config_from_section(const config::Section& s);

}  // namespace lfc::lfcd
