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
//   stats_file: path of the JSON statistics written at exit ("" = none)
//
// A bad file throws lfc::config::ConfigError "file:line: key.path: reason"; lfcd prints it and
// exits with status 2. Not RT-safe.

#include "lfc/dds/config.hpp"
#include "lfc/guidance/trajectory.hpp"
#include "lfc/lfcd/config.hpp"
#include "lfc/model/vehicle.hpp"
#include "lfc/rt/thread.hpp"
#include "lfc/scenario/scenario.hpp"

#include <string>

namespace lfc::lfcd {

struct ReferenceConfig {
  double takeoff_speed_mps = 0.5;  ///< climb rate of the TAKEOFF reference
  double yaw_rad = 0.0;            ///< heading held in every state (ENU, from +x)
  double hover_filter_s = 1.0;     ///< time constant of the hover-thrust estimate
};

struct DaemonConfig {
  std::string file;
  OutputMode output_mode = OutputMode::kAttitude;
  model::VehicleParams vehicle;
  scenario::GainSet gains;
  guidance::Trajectory mission = guidance::Trajectory::hover(Eigen::Vector3d::Zero());
  double mission_duration_s = 0.0;
  std::string mission_name;
  std::string mission_file;  ///< where each named file was found (lfcd --check-config says)
  std::string vehicle_file;
  std::string gains_file;
  rt::ThreadConfig mocap_thread;
  rt::ThreadConfig reference_thread;
  rt::ThreadConfig position_thread;
  rt::ThreadConfig can_thread;
  flight::Config flight;
  flight::LevelDescent::Config descent;
  CanConfig can;
  TelemetryConfig telemetry;
  LoggingConfig logging;
  ReferenceConfig reference;
  dds::DdsConfig dds;
  std::string stats_file;

  static DaemonConfig load(const std::string& path);
  static DaemonConfig from_section(const config::Section& root);
};

}  // namespace lfc::lfcd
