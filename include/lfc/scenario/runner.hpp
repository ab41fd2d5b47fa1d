#pragma once
// lfc::scenario::Runner: runs a Scenario in simulated time through the same code the daemon
// runs (LfcGenerator -> PositionController -> AttitudeController -> Mixer) on the Quadrotor
// plant, and measures it.
//
// Rates: plant RK4 and attitude loop at 500 Hz, LFC generator and position loop at 100 Hz (the
// mocap rate), trajectory rows at 20 Hz. Deterministic: the same scenario gives the same bytes.
//
// Metrics (Summary): min_clearance_m (over every plant step and obstacle, vehicle centre to
// obstacle surface), collision (min_clearance_m < body_radius_m), max_deviation_m and
// final_error_m (|p - ideal reference|), rms_tracking_error_m (over t >= warmup_s while no
// detection zone contains the ideal reference), zone_exit_time_s (last time a zone contained the
// ideal reference; -1 if never), recovery_time_s (from zone_exit_time_s to the last time the
// error exceeded 5 cm; -1 if no zone), recovered (error <= 5 cm at the end), swing_m (peak-to-peak
// vehicle-to-surface distance over the last kSwingWindow_s of the run, for an obstacle whose
// zone holds the leader or the vehicle all that time: a sustained oscillation where the
// reference rests against a field; 0 when no zone holds either at the end), overrun_steps and barrier_steps (generator steps with an
// obstacle it could not get away from / with its keep-out acting), realtime_factor
// (simulated seconds per second of this thread's CPU time, CSV writing included: the speed on
// one core regardless of the machine's load).
//
// Not real-time code: allocates at set-up and writes the CSV through an ostream. The loop
// itself does no allocation.

#include "lfc/scenario/scenario.hpp"

#include <iosfwd>
#include <span>
#include <string>
#include <vector>

namespace lfc::scenario {

struct ObstacleSummary {
  double min_clearance_m = 0.0;
  double time_of_min_s = 0.0;
  Eigen::Vector3d pos_at_min_W_m = Eigen::Vector3d::Zero();
  double radius_m = 0.0;
  double zone_radius_m = 0.0;
};

struct Summary {
  std::string name;
  double duration_s = 0.0;
  double body_radius_m = 0.0;
  double min_clearance_m = 0.0;
  bool collision = false;
  double max_deviation_m = 0.0;
  double rms_tracking_error_m = 0.0;
  double final_error_m = 0.0;
  double zone_exit_time_s = -1.0;
  double recovery_time_s = -1.0;
  bool recovered = true;
  double max_tilt_deg = 0.0;
  double swing_m = 0.0;
  std::size_t barrier_steps = 0;
  std::size_t overrun_steps = 0;
  double motor_saturation_fraction = 0.0;
  std::size_t rejected_steps = 0;  ///< steps whose inputs were rejected (NaN/inf)
  bool finite = true;              ///< no NaN/inf reached a state or a motor command
  double realtime_factor = 0.0;
  std::vector<ObstacleSummary> obstacles;
};

class Runner {
 public:
  static constexpr double kPhysicsRate_hz = 500.0;
  static constexpr int kControlDivider = 5;  // 100 Hz
  static constexpr int kLogDivider = 25;     // 20 Hz
  static constexpr double kWarmup_s = 5.0;
  static constexpr double kBackWithin_m = 0.05;
  static constexpr double kSwingWindow_s = 5.0;

  explicit Runner(const Scenario& scenario);

  /// Runs the whole scenario. When csv is not null, writes the header and one row per log step
  /// (time, ideal reference, LFC reference, state, V_ob, obstacle positions, motor commands).
  Summary run(std::ostream* csv);

 private:
  const Scenario& sc_;
};

/// A fleet's run (Scenario::fleet): each vehicle's own Summary against its own ideal reference
/// (the leader plus its offset; where it holds once stopped), and the fleet's figures:
/// min_inter_vehicle_distance_m (centre to centre, every pair, every plant step) and its margin
/// over the pair's body radii, formation_rms_error_m (over t >= kWarmup_s while no moving
/// vehicle's ideal reference is in an obstacle's detection zone or another vehicle's zone: the
/// RMS of (p_i - d_i) minus their mean over the moving vehicles, from formation_acquired_s on),
/// formation_acquired_s (the first such sample with every moving vehicle within
/// kFormationAcquired_m of its place: a fleet that starts out of formation, as in a swap, is
/// judged on keeping it, not on the transit; -1 when never, and then the RMS is over every
/// sample from the warm-up on), collision (a vehicle with an obstacle, or two vehicles closer
/// than their radii).
struct FleetSummary {
  std::string name;
  double duration_s = 0.0;
  std::string graph;
  double min_inter_vehicle_distance_m = 0.0;
  double min_inter_vehicle_margin_m = 0.0;  ///< min over pairs of distance - (r_i + r_j)
  double formation_rms_error_m = 0.0;
  double formation_acquired_s = -1.0;
  bool collision = false;
  std::vector<std::string> names;
  std::vector<Summary> vehicles;
  double realtime_factor = 0.0;
};

/// FleetRunner: the vehicles of Scenario::fleet in one deterministic run, in lockstep at the
/// rates of Runner. At each 100 Hz step every vehicle's generator sees the others as they are
/// seen (the sensed state with sensing, else the truth) at that step: FleetMember with its
/// offset, body radius and whether it is a consensus neighbour (the graph's edges; a stopped
/// vehicle is no one's neighbour, but everyone's obstacle).
class FleetRunner {
 public:
  /// The settling band of formation_acquired_s: twice the formation goal (5 cm).
  static constexpr double kFormationAcquired_m = 0.10;

  explicit FleetRunner(const Scenario& scenario);  ///< scenario.fleet must be set
  /// csvs[i] (null: none) receives vehicle i's trajectory rows, as Runner's.
  FleetSummary run(std::span<std::ostream* const> csvs);

 private:
  const Scenario& sc_;
};

std::string to_json(const FleetSummary& s, bool include_timing = true);

/// summary.json text. With include_timing false the realtime_factor key is left out, so the
/// text is byte-identical between runs.
std::string to_json(const Summary& s, bool include_timing = true);
/// obstacles.csv: one row per obstacle at its closest approach (for the plots).
std::string obstacles_csv(const Summary& s);

}  // namespace lfc::scenario
