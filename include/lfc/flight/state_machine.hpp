#pragma once
// lfc::flight: the flight state machine and the failsafe policy, as a pure step function.
//
//   DISARMED --arm (pre-flight checks)--> ARMED --takeoff--> TAKEOFF --reached--> HOLD
//   HOLD <--mission / hold--> MISSION --complete--> HOLD
//   TAKEOFF | HOLD | MISSION --land--> LAND --landed--> DISARMED
//   ARMED --disarm--> DISARMED;  any --kill--> KILLED --disarm--> DISARMED
//
// Legal transitions are exactly the ones above plus the failsafes below; anything else is
// rejected with a Reason. Every transition carries a Reason too, so the daemon can log and
// publish why the vehicle did what it did.
//
// Failsafes (defaults from docs field-numbers: ArduPilot 500 ms external-nav freshness, PX4
// 1200 ms ESC offline, AP_Periph 200 ms ESC command timeout):
//   mocap older than mocap_stale_ms (100 ms) in flight -> Action::kLevelDescend (attitude level,
//     thrust a little below the last hover estimate); the state is kept, so a short glitch that
//     recovers before mocap_lost_ms resumes what the vehicle was doing;
//   mocap older than mocap_lost_ms (500 ms) -> LAND, blind (kLevelDescend) until the estimated
//     touchdown time plus a margin, then DISARMED (motors stopped);
//   attitude mode (attitude_by_fc: the flight controller flies attitude, lfcd steers it), graded
//     on the age of the last ahrs.Solution, which says the flight controller is alive:
//     older than ahrs_late_ms (100 ms) -> a warning and a counter (Output::ahrs_late,
//     ahrs_late_events), nothing else; older than ahrs_hold_ms (500 ms) in TAKEOFF or MISSION ->
//     HOLD; older than ahrs_land_ms (1500 ms) -> LAND; motors stopped only when the flight
//     controller is also silent by its NodeStatus and ahrs is older than fc_lost_ms (5000 ms):
//     then nothing can control the vehicle. Recovery: a fresh ahrs.Solution clears the warning
//     and, in HOLD, the failsafe (the operator may resume the mission); a LAND goes on;
//   motors mode (lfcd's own attitude loop): the same ladder on the age of the ahrs.Solution
//     (late: a warning; HOLD; LAND), while the attitude loop flies on the mocap orientation
//     (OutputStage) from can.ahrs_timeout_ms on (kAhrsLateMocapHold, kAhrsLostMocapLand); the
//     ahrs stale and mocap lost too: nothing can tell the attitude, DISARMED, motors stopped;
//   an ESC offline or unhealthy in flight -> LAND or stop, as configured (esc_failure_action);
//   deadline misses, judged per RT loop: a window of deadline_window_s in which one loop missed
//     more than deadline_miss_limit deadlines is a burst, a warning and a counter
//     (Output::deadline_bursts); bursts in deadline_land_windows consecutive windows -> LAND.
//     Per loop, not summed: a stall of the whole machine (every loop late at once) is one event
//     per loop, not four; sustained overload of any one loop is a burst every window;
//   the geofence box breached -> HOLD at the fence point for geofence_hold_s, then LAND.
//
// Frames and units: world W is ENU (z up), metres, seconds, nanoseconds of CLOCK_MONOTONIC.
// Threading: a StateMachine is owned by one thread (the reference generator); step() and
// command() are RT-safe (no allocation, no locks, no exceptions, no I/O). The constructor
// validates its Config and throws std::invalid_argument naming the field; not RT-safe.

#include "lfc/common/config.hpp"

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <span>

namespace lfc::flight {

enum class State : std::uint8_t { kDisarmed, kArmed, kTakeoff, kHold, kMission, kLand, kKilled };

enum class Command : std::uint8_t { kArm, kDisarm, kTakeoff, kHold, kMission, kLand, kKill };

/// What the control side must do in the current state.
enum class Action : std::uint8_t {
  kMotorsOff,       ///< explicit zero commands to every ESC (DISARMED, KILLED)
  kIdle,            ///< armed on the ground: motors at idle, no position control
  kTrack,           ///< position loop tracks the reference chosen by Output::target
  kLevelDescend,    ///< no usable position: attitude level, thrust below the hover estimate
};

/// The reference the generator should produce while Action::kTrack.
enum class Target : std::uint8_t {
  kNone,
  kTakeoff,   ///< climb from the ground point to Output::point_W_m (takeoff height)
  kHold,      ///< hold Output::point_W_m
  kMission,   ///< the LFC trajectory with obstacle avoidance
  kLand,      ///< descend at land_speed_mps below Output::point_W_m (x, y kept)
};

enum class Failsafe : std::uint8_t {
  kNone,
  kMocapStale,       ///< mocap older than mocap_stale_ms
  kMocapLost,        ///< mocap older than mocap_lost_ms
  kAttitudeOffline,  ///< the attitude controller / AHRS node went offline
  kAhrsLate,         ///< the ahrs.Solution late or lost: HOLD, then LAND (motors mode: flown on
                     ///< the mocap orientation meanwhile)
  kEscFailure,       ///< an ESC offline or reporting errors
  kDeadlineMisses,   ///< too many deadline misses in the window
  kGeofence,         ///< outside the geofence box
};

enum class Reason : std::uint8_t {
  kNone,
  // accepted commands
  kArmCommand,
  kDisarmCommand,
  kTakeoffCommand,
  kHoldCommand,
  kMissionCommand,
  kLandCommand,
  kKillCommand,
  // automatic progress
  kTakeoffReached,
  kMissionComplete,
  kLanded,
  kBlindLandingComplete,
  kMocapRecovered,
  // failsafes
  kMocapStale,
  kMocapLost,
  kAttitudeOffline,
  kAhrsLateHold,
  kAhrsLostLand,
  kAhrsLostMocapLand,
  kAhrsLateMocapHold,
  kEscFailureLand,
  kEscFailureStop,
  kDeadlineMisses,
  kGeofenceBreach,
  kGeofenceHoldElapsed,
  // rejections
  kRejectNotDisarmed,
  kRejectNotArmed,
  kRejectNotFlying,
  kRejectFlying,
  kRejectNotHolding,
  kRejectKilled,
  kRejectAlreadyInState,
  kRejectMocapNever,
  kRejectMocapStale,
  kRejectMocapRate,
  kRejectAttitudeOffline,
  kRejectEscOffline,
  kRejectEscUnhealthy,
  kRejectOutsideGeofence,
  kRejectNoMission,
  kRejectFailsafeActive,
  kRejectUnknownCommand,
};

/// A static, human-readable text for each enum value. RT-safe.
const char* to_string(State s) noexcept;
const char* to_string(Command c) noexcept;
const char* to_string(Action a) noexcept;
const char* to_string(Target t) noexcept;
const char* to_string(Failsafe f) noexcept;
const char* to_string(Reason r) noexcept;
/// True for the kReject* reasons.
bool is_rejection(Reason r) noexcept;
/// True for the failsafe reasons (kMocapStale .. kGeofenceHoldElapsed).
bool is_failsafe(Reason r) noexcept;

enum class EscFailureAction : std::uint8_t { kLand, kStop };

struct Config {
  // Mocap freshness (ms) and rate window (Hz) for arming.
  double mocap_stale_ms = 100.0;
  double mocap_lost_ms = 500.0;
  double mocap_min_rate_hz = 80.0;   ///< Crazyswarm2 warns outside 80-120 Hz
  double mocap_max_rate_hz = 120.0;
  // Takeoff and landing.
  double takeoff_height_m = 1.2;      ///< above the ground point captured at takeoff
  double takeoff_tolerance_m = 0.05;  ///< |z - target| to call TAKEOFF done
  double land_speed_mps = 0.3;
  double landed_height_m = 0.05;      ///< above the ground point
  double landed_speed_mps = 0.1;      ///< |v| below this, for landed_time_s
  double landed_time_s = 0.5;
  // Blind descent (no mocap): speed used to estimate the time to the ground, plus a margin.
  double blind_descent_speed_mps = 0.3;
  double blind_landing_margin_s = 2.0;
  // The attitude link. attitude_by_fc: a flight controller flies attitude (output_mode
  // attitude) and the graded ahrs rules apply; false: lfcd's own attitude loop (motors mode).
  bool attitude_by_fc = false;
  double ahrs_late_ms = 100.0;   ///< warning and counter
  double ahrs_hold_ms = 500.0;   ///< TAKEOFF / MISSION -> HOLD
  double ahrs_land_ms = 1500.0;  ///< -> LAND
  double fc_lost_ms = 5000.0;    ///< and NodeStatus silent too -> motors stopped (> a ridden-out bus outage)
  // Failures.
  EscFailureAction esc_failure_action = EscFailureAction::kLand;
  /// More than this many missed deadlines of one loop in a window: a burst. 20 of a 100 Hz loop's
  /// 100 cycles: sporadic lateness (a stall of the machine) is the freshness failsafes' business;
  /// a loop that cannot keep up (every cycle late) is a burst in every window.
  std::uint32_t deadline_miss_limit = 20;
  double deadline_window_s = 1.0;
  std::uint32_t deadline_land_windows = 3;  ///< bursts in this many consecutive windows -> LAND
  // Geofence box in W (m); hold at the fence for geofence_hold_s, then land.
  Eigen::Vector3d geofence_min_W_m{-3.0, -3.0, -0.5};
  Eigen::Vector3d geofence_max_W_m{3.0, 3.0, 2.5};
  double geofence_hold_s = 2.0;

  /// The number keys of lfcd.yaml's flight section with their ranges: the tables that the loader
  /// reads through and the StateMachine's constructor checks (besides its cross-key rules).
  static const std::array<config::NumberKey<Config>, 16>& number_keys();
  static const std::array<config::IntegerKey<Config>, 2>& integer_keys();
};

/// The most RT loops whose deadline misses the state machine judges (lfcd has four).
inline constexpr std::size_t kMaxLoops = 8;

/// Everything the state machine looks at, sampled once per step. Unset means "not known":
/// mocap_received false makes the position fields meaningless.
struct Inputs {
  std::int64_t now_ns = 0;
  bool mocap_received = false;        ///< at least one valid sample since start
  std::int64_t mocap_age_ns = 0;      ///< now - arrival of the latest valid sample
  double mocap_rate_hz = 0.0;         ///< measured arrival rate
  Eigen::Vector3d pos_W_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d vel_W_mps = Eigen::Vector3d::Zero();
  bool attitude_online = false;       ///< attitude controller (attitude mode) / AHRS (motors mode)
  std::int64_t ahrs_age_ns = -1;      ///< now - the last ahrs.Solution; -1: none yet
  bool fc_node_online = false;        ///< the flight controller's NodeStatus fresh, health below critical
  bool escs_online = false;           ///< every configured ESC reported within its timeout
  bool escs_healthy = false;          ///< and none reports an error
  /// Each RT loop's cumulative missed deadlines (its deadline monitor's count); unused loops 0.
  std::array<std::uint64_t, kMaxLoops> loop_misses{};
  bool mission_loaded = false;
  bool mission_complete = false;
};

struct Transition {
  State from = State::kDisarmed;
  State to = State::kDisarmed;
  Reason reason = Reason::kNone;
  std::int64_t stamp_ns = 0;
};

struct Output {
  State state = State::kDisarmed;
  Action action = Action::kMotorsOff;
  Target target = Target::kNone;
  Failsafe failsafe = Failsafe::kNone;
  /// Takeoff target, hold point, fence point or landing point (x, y used), in W.
  Eigen::Vector3d point_W_m = Eigen::Vector3d::Zero();
  /// Ground height captured at arming (W z of the vehicle on the ground).
  double ground_z_m = 0.0;
  /// Incremented on every transition; compare to see whether `last` is new.
  std::uint32_t transitions = 0;
  Transition last{};
  /// The last kRecent transitions, transition n (counted from 1) at recent[(n - 1) % kRecent]: a
  /// command and failsafes in one step are each reported (transitions_since).
  static constexpr std::size_t kRecent = 8;
  std::array<Transition, kRecent> recent{};
  /// The transitions after the seen-th, oldest first, into out (at most its size and kRecent);
  /// how many. RT-safe.
  std::size_t transitions_since(std::uint32_t seen, std::span<Transition> out) const noexcept;
  /// Attitude mode: the last ahrs.Solution is older than ahrs_late_ms now (a warning), and how
  /// many times it became so since start.
  bool ahrs_late = false;
  std::uint32_t ahrs_late_events = 0;
  /// Windows with more than deadline_miss_limit misses since start (each a warning).
  std::uint32_t deadline_bursts = 0;
};

/// The answer to a command: accepted (with the transition it caused) or rejected with why.
struct CommandResult {
  bool accepted = false;
  Reason reason = Reason::kNone;
};

class StateMachine {
 public:
  explicit StateMachine(const Config& config);
  StateMachine(const StateMachine&) = default;
  StateMachine& operator=(const StateMachine&) = default;

  /// Applies an operator command against the latest inputs. RT-safe.
  CommandResult command(Command c, const Inputs& in) noexcept;
  /// Advances automatic transitions and failsafes. Call at the generator's rate. RT-safe.
  const Output& step(const Inputs& in) noexcept;

  [[nodiscard]] const Output& output() const noexcept { return out_; }
  [[nodiscard]] const Config& config() const noexcept { return cfg_; }

 private:
  void go(State to, Reason why, std::int64_t now_ns) noexcept;
  /// Every transition and in-state event goes through here (last, recent, the counter).
  void record(const Transition& t) noexcept;
  void set_track(Target t, const Eigen::Vector3d& point) noexcept;
  [[nodiscard]] Reason preflight(const Inputs& in) const noexcept;
  [[nodiscard]] bool flying() const noexcept;
  [[nodiscard]] bool inside_fence(const Eigen::Vector3d& p) const noexcept;
  [[nodiscard]] bool mocap_fresh(const Inputs& in) const noexcept;
  void start_blind_landing(const Inputs& in) noexcept;
  void update_deadline_window(const Inputs& in) noexcept;
  /// The graded attitude-mode rules; true when the step is over (motors stopped).
  bool grade_ahrs(const Inputs& in, bool mocap_lost) noexcept;

  Config cfg_;
  Output out_;
  Eigen::Vector3d last_pos_W_m_ = Eigen::Vector3d::Zero();
  bool have_last_pos_ = false;
  std::int64_t landed_since_ns_ = -1;
  std::int64_t blind_until_ns_ = 0;
  std::int64_t fence_hold_until_ns_ = 0;
  std::int64_t window_start_ns_ = -1;
  std::int64_t bus_unheard_ns_ = -1;  ///< the last step without every ESC's report (-1: none yet)
  std::array<std::uint64_t, kMaxLoops> window_start_misses_{};
  bool deadline_tripped_ = false;
  bool window_over_ = false;          ///< the current window has had its burst
  std::uint32_t burst_streak_ = 0;    ///< consecutive windows with a burst
  Action saved_action_ = Action::kTrack;  ///< restored when stale mocap recovers
  Failsafe saved_failsafe_ = Failsafe::kNone;
};

}  // namespace lfc::flight
