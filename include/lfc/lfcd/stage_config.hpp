#pragma once
// lfc::lfcd::StageConfig: the part of config/lfcd.yaml that the four RT threads' pure stages
// (src/lfcd/threads/<thread>/*_stage.*) compute with: output mode, vehicle, gains, mission,
// flight policy, descent, the CAN bus's health limits, the reference and the fleet. No DDS, no thread
// set-up: DaemonConfig (daemon_config.hpp) adds those, so the stages' library needs neither.
// The sections' own structs (ReferenceConfig, CanConfig, ...) and parsers are in config.hpp.

#include "lfc/guidance/trajectory.hpp"
#include "lfc/lfcd/config.hpp"
#include "lfc/lfcd/fleet.hpp"
#include "lfc/model/vehicle.hpp"
#include "lfc/scenario/scenario.hpp"

namespace lfc::lfcd {

struct StageConfig {
  OutputMode output_mode = OutputMode::kAttitude;
  model::VehicleParams vehicle;
  scenario::GainSet gains;
  guidance::Trajectory mission = guidance::Trajectory::hover(Eigen::Vector3d::Zero());
  double mission_duration_s = 0.0;
  flight::Config flight;
  flight::LevelDescent::Config descent;
  CanConfig can;
  ReferenceConfig reference;
  FleetConfig fleet;  ///< fleet: (lfc/lfcd/fleet.hpp); name "" = a single vehicle
};

}  // namespace lfc::lfcd
