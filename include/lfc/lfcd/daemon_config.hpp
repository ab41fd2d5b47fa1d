#pragma once
// lfc::lfcd::DaemonConfig: the whole of config/lfcd.yaml, validated once at start-up.
// config/lfcd.yaml documents every key with its unit; this header is the schema:
//
//   output_mode: attitude | motors
//   mission: a scenario (config/sim-scenarios/<name>.yaml or a path): vehicle, gains, the
//            MISSION reference trajectory and its duration_s
//   vehicle, gains: optional overrides of the mission's (config/vehicles, config/gains)
//   threads: {mocap_input, reference_generator, position_loop, can_interface}: lfc::rt
//            ThreadConfig mappings (priority, cpus, mode, period_us, deadline_us, ...)
//   flight, can, telemetry, logging: lfc/lfcd/config.hpp
//   reference: {takeoff_speed_mps, yaw_rad, hover_filter_s}
//   dds: lfc/dds/config.hpp
//   fleet: {name, command_topic, stale_ms, min_rate_hz, ...}: lfc/lfcd/fleet.hpp; with a name the
//          roster is the mission's fleet: section and every dds topic lives under rt/<name>/lfc
//   stats_file: path of the JSON statistics written at exit ("" = none)
//
// A bad file throws lfc::config::ConfigError "file:line: key.path: reason"; lfcd prints it and
// exits with status 2. Not RT-safe.

#include "lfc/dds/config.hpp"
#include "lfc/lfcd/config.hpp"
#include "lfc/lfcd/stage_config.hpp"
#include "lfc/rt/thread.hpp"

#include <string>
#include <vector>

namespace lfc::lfcd {

/// The stages' part (StageConfig, stage_config.hpp) and what only the daemon's I/O and threads
/// use: file names, thread set-up, telemetry, DDS, statistics.
struct DaemonConfig : StageConfig {
  std::string file;
  std::string mission_name;
  std::string mission_file;  ///< where each named file was found (lfcd --check-config says)
  std::string vehicle_file;
  std::string gains_file;
  rt::ThreadConfig mocap_thread;
  rt::ThreadConfig reference_thread;
  rt::ThreadConfig position_thread;
  rt::ThreadConfig can_thread;
  /// threads.others_cpus: the CPUs of every thread that is not one of the four (the DDS
  /// library's, the logger's, telemetry, commands, the supervisor); empty: any CPU.
  std::vector<int> others_cpus;
  TelemetryConfig telemetry;
  LoggingConfig logging;
  dds::DdsConfig dds;
  std::string stats_file;

  static DaemonConfig load(const std::string& path);
  static DaemonConfig from_section(const config::Section& root);
};

}  // namespace lfc::lfcd
