#pragma once
// lfc::sim::SimConfig: config/sim.yaml, the simulated vehicle, mocap system and bus.
// config/sim.yaml documents each key with its unit. Loading is start-up code: it allocates
// and throws lfc::config::ConfigError "file:line: key: reason"; lfc-sim exits with status 2.

#include "lfc/can/bus_name.hpp"
#include "lfc/common/config.hpp"
#include "lfc/dds/config.hpp"
#include "lfc/scenario/scenario.hpp"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace lfc::sim {

enum class FaultKind : std::uint8_t {
  kMocapDropout,  ///< no mocap samples published
  kMocapLatency,  ///< extra latency_ms added to every sample
  kMocapNan,      ///< samples carry NaN positions
  kMocapJump,     ///< samples jump by jump_m along x
  kSilentNode,    ///< node_id stops transmitting (it still acts on what it receives)
  kFailedEsc,     ///< ESC esc_index stops its motor and counts errors
  kAhrsPause,     ///< the flight controller stops ahrs.Solution only (its NodeStatus goes on)
  kMocapRate,     ///< mocap published at rate_hz instead of mocap.rate_hz
  kMocapJitter,   ///< each sample delayed by a further uniform 0..jitter_ms (order kept)
  kEscErrors,     ///< ESC esc_index keeps its motor running and reports errors (one per physics step)
};
const char* to_string(FaultKind k) noexcept;
/// "mocap_dropout", ... -> kind; false when unknown.
bool fault_kind_from_string(const std::string& s, FaultKind& out) noexcept;

struct Fault {
  FaultKind kind = FaultKind::kMocapDropout;
  double start_s = 0.0;      ///< from the reference event (see from_takeoff)
  double duration_s = 0.0;   ///< 0 = until the end
  bool from_takeoff = false; ///< start_s counts from the first lift-off instead of the start
  std::uint8_t node_id = 0;  ///< kSilentNode
  std::uint8_t esc_index = 0;  ///< kFailedEsc
  double latency_ms = 0.0;   ///< kMocapLatency
  double jump_m = 0.0;       ///< kMocapJump
  double rate_hz = 0.0;      ///< kMocapRate
  double jitter_ms = 0.0;    ///< kMocapJitter

  /// The number keys of a faults entry with their ranges: start_s and duration_s, read for every
  /// kind; the kinds' arguments (each kind reads its own, required), for sim.yaml and the
  /// command line alike.
  static const std::array<config::NumberKey<Fault>, 2>& number_keys();
  static const std::array<config::NumberKey<Fault>, 4>& argument_keys();
  static const std::array<config::IntegerKey<Fault>, 2>& integer_argument_keys();
};

struct MocapSimConfig {
  double rate_hz = 100.0;
  double latency_ms = 5.0;        ///< capture to publication
  double noise_pos_m = 0.0005;    ///< std dev per axis
  double noise_rot_rad = 0.001;   ///< std dev per axis (small rotation)
  double dropout_probability = 0.0;  ///< each sample independently
  std::uint32_t seed = 1;

  /// The keys of sim.yaml's mocap section with their ranges (loading uses these tables).
  static const std::array<config::NumberKey<MocapSimConfig>, 5>& number_keys();
  static const std::array<config::IntegerKey<MocapSimConfig>, 1>& integer_keys();
};

struct CanSimConfig {
  std::string interface = "vcan0";   ///< vcan0 (SocketCAN) | mcast:B (lfc/can/bus_name.hpp)
  can::MulticastOptions mcast;       ///< mcast:B only
  std::uint8_t fc_node_id = 10;
  std::vector<std::uint8_t> esc_node_ids{20, 21, 22, 23};
  double ahrs_rate_hz = 200.0;
  double esc_status_rate_hz = 10.0;
  double esc_timeout_ms = 200.0;
  double setpoint_timeout_ms = 200.0;
  double offboard_loss_ms = 1000.0;     ///< in the air: the last setpoint flown this long (PX4 COM_OF_LOSS_T)
  double failsafe_descent_mps = 0.3;    ///< then the FC's own level descent

  /// The number keys of sim.yaml's can section with their ranges (loading uses this table).
  static const std::array<config::NumberKey<CanSimConfig>, 6>& number_keys();
};

/// When the scenario's obstacles start moving (their motion's t = 0).
enum class ObstacleClock : std::uint8_t {
  kStart,    ///< at lfc-sim's start (as offline)
  kCommand,  ///< at the `obstacles_start` line on stdin; until then they rest at their t = 0 state
};

struct SimConfig {
  std::string file;
  scenario::Scenario scenario;     ///< vehicle, gains (onboard attitude loop), obstacles, start
  std::string fleet_vehicle;       ///< fleet_vehicle: NAME of a fleet scenario ("" = the single vehicle)
  double ground_z_m = 0.0;
  double physics_rate_hz = 400.0;  ///< plant and onboard attitude loop
  double io_rate_hz = 100.0;       ///< bus and mocap ticks (physics runs substeps in between)
  double obstacles_rate_hz = 10.0;  ///< ObstacleArray publication (bodies go at mocap.rate_hz)
  ObstacleClock obstacles_clock = ObstacleClock::kStart;
  double trajectory_rate_hz = 50.0;
  MocapSimConfig mocap;
  CanSimConfig can;
  /// lfcd's schema. dds.obstacles says what is published: source array | bodies | both (the
  /// ObstacleArray at obstacles_rate_hz; each body of dds.obstacles.bodies as a PoseStamped on
  /// its topic with the vehicle's mocap rate, latency and noise; body id k is the scenario's
  /// k-th obstacle, as in the array).
  dds::DdsConfig dds;
  std::vector<Fault> faults;

  static SimConfig load(const std::string& path);
  static SimConfig from_section(const config::Section& root);
  /// The number keys at sim.yaml's top level with their ranges (loading uses this table).
  static const std::array<config::NumberKey<SimConfig>, 5>& number_keys();
};

/// One fault from a mapping {kind, start_s, duration_s, from, node_id, esc_index, latency_ms,
/// jump_m, rate_hz, jitter_ms}. Throws ConfigError.
Fault fault_from_section(const config::Section& s);
/// One fault from a command line "kind [args]" (stdin of lfc-sim), starting now:
///   mocap_dropout [duration_s] | mocap_latency <ms> [duration_s] | mocap_nan [duration_s]
///   mocap_jump <m> [duration_s] | silent_node <id> [duration_s] | failed_esc <index> [duration_s]
///   ahrs_pause [duration_s] | mocap_rate <hz> [duration_s] | mocap_jitter <ms> [duration_s]
/// Returns "" on success, else the reason. Not RT-safe.
std::string fault_from_command(const std::string& line, Fault& out);

}  // namespace lfc::sim
