#include "lfc/flight/state_machine.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace lfc::flight {

namespace {

constexpr double kNsPerMs = 1e6;
constexpr double kNsPerS = 1e9;

void require(bool ok, const char* field, const char* why) {
  if (!ok) throw std::invalid_argument(std::string("flight::Config.") + field + ": " + why);
}

bool positive(double v) { return std::isfinite(v) && v > 0.0; }

}  // namespace

const char* to_string(State s) noexcept {
  switch (s) {
    case State::kDisarmed: return "DISARMED";
    case State::kArmed: return "ARMED";
    case State::kTakeoff: return "TAKEOFF";
    case State::kHold: return "HOLD";
    case State::kMission: return "MISSION";
    case State::kLand: return "LAND";
    case State::kKilled: return "KILLED";
  }
  return "?";
}

const char* to_string(Command c) noexcept {
  switch (c) {
    case Command::kArm: return "arm";
    case Command::kDisarm: return "disarm";
    case Command::kTakeoff: return "takeoff";
    case Command::kHold: return "hold";
    case Command::kMission: return "mission";
    case Command::kLand: return "land";
    case Command::kKill: return "kill";
  }
  return "?";
}

const char* to_string(Action a) noexcept {
  switch (a) {
    case Action::kMotorsOff: return "motors_off";
    case Action::kIdle: return "idle";
    case Action::kTrack: return "track";
    case Action::kLevelDescend: return "level_descend";
  }
  return "?";
}

const char* to_string(Target t) noexcept {
  switch (t) {
    case Target::kNone: return "none";
    case Target::kTakeoff: return "takeoff";
    case Target::kHold: return "hold";
    case Target::kMission: return "mission";
    case Target::kLand: return "land";
  }
  return "?";
}

const char* to_string(Failsafe f) noexcept {
  switch (f) {
    case Failsafe::kNone: return "none";
    case Failsafe::kMocapStale: return "mocap_stale";
    case Failsafe::kMocapLost: return "mocap_lost";
    case Failsafe::kAttitudeOffline: return "attitude_offline";
    case Failsafe::kAhrsLate: return "ahrs_late";
    case Failsafe::kEscFailure: return "esc_failure";
    case Failsafe::kDeadlineMisses: return "deadline_misses";
    case Failsafe::kGeofence: return "geofence";
  }
  return "?";
}

const char* to_string(Reason r) noexcept {
  switch (r) {
    case Reason::kNone: return "none";
    case Reason::kArmCommand: return "arm command, pre-flight checks passed";
    case Reason::kDisarmCommand: return "disarm command";
    case Reason::kTakeoffCommand: return "takeoff command";
    case Reason::kHoldCommand: return "hold command";
    case Reason::kMissionCommand: return "mission command";
    case Reason::kLandCommand: return "land command";
    case Reason::kKillCommand: return "kill command: motors stopped";
    case Reason::kTakeoffReached: return "takeoff height reached";
    case Reason::kMissionComplete: return "mission complete";
    case Reason::kLanded: return "landed: on the ground and still";
    case Reason::kBlindLandingComplete: return "blind landing complete: motors stopped";
    case Reason::kMocapRecovered: return "mocap recovered";
    case Reason::kMocapStale: return "failsafe: mocap stale, attitude level and descending";
    case Reason::kMocapLost: return "failsafe: mocap lost, blind descent to landing";
    case Reason::kAttitudeOffline: return "failsafe: attitude controller offline, motors stopped";
    case Reason::kAhrsLateHold: return "failsafe: flight controller's ahrs.Solution late, holding position";
    case Reason::kAhrsLostLand: return "failsafe: flight controller's ahrs.Solution lost, landing";
    case Reason::kAhrsLostMocapLand: return "failsafe: ahrs.Solution lost, landing on the mocap orientation";
    case Reason::kAhrsLateMocapHold: return "failsafe: ahrs.Solution late, holding position on the mocap orientation";
    case Reason::kEscFailureLand: return "failsafe: ESC offline or failed, landing";
    case Reason::kEscFailureStop: return "failsafe: ESC offline or failed, motors stopped";
    case Reason::kDeadlineMisses: return "failsafe: repeated deadline misses, landing";
    case Reason::kGeofenceBreach: return "failsafe: geofence breached, holding at the fence";
    case Reason::kGeofenceHoldElapsed: return "failsafe: geofence hold elapsed, landing";
    case Reason::kRejectNotDisarmed: return "rejected: only allowed when DISARMED";
    case Reason::kRejectNotArmed: return "rejected: only allowed when ARMED";
    case Reason::kRejectNotFlying: return "rejected: not flying";
    case Reason::kRejectFlying: return "rejected: flying (land or kill first)";
    case Reason::kRejectNotHolding: return "rejected: only allowed in HOLD";
    case Reason::kRejectKilled: return "rejected: KILLED (disarm to reset)";
    case Reason::kRejectAlreadyInState: return "rejected: already in that state";
    case Reason::kRejectMocapNever: return "rejected: no mocap sample received";
    case Reason::kRejectMocapStale: return "rejected: mocap stale";
    case Reason::kRejectMocapRate: return "rejected: mocap rate outside the allowed window";
    case Reason::kRejectAttitudeOffline: return "rejected: attitude controller offline";
    case Reason::kRejectEscOffline: return "rejected: an ESC is offline";
    case Reason::kRejectEscUnhealthy: return "rejected: an ESC reports an error";
    case Reason::kRejectOutsideGeofence: return "rejected: outside the geofence";
    case Reason::kRejectNoMission: return "rejected: no mission loaded";
    case Reason::kRejectFailsafeActive: return "rejected: a failsafe is active";
    case Reason::kRejectUnknownCommand: return "rejected: unknown command";
  }
  return "?";
}

bool is_rejection(Reason r) noexcept {
  return static_cast<std::uint8_t>(r) >= static_cast<std::uint8_t>(Reason::kRejectNotDisarmed);
}

bool is_failsafe(Reason r) noexcept {
  const auto v = static_cast<std::uint8_t>(r);
  return v >= static_cast<std::uint8_t>(Reason::kMocapStale) &&
         v <= static_cast<std::uint8_t>(Reason::kGeofenceHoldElapsed);
}

const std::array<config::NumberKey<Config>, 16>& Config::number_keys() {
  using config::Range;
  static const std::array<config::NumberKey<Config>, 16> keys{{
      {"mocap_stale_ms", &Config::mocap_stale_ms, Range{1, 10000}},
      {"mocap_lost_ms", &Config::mocap_lost_ms, Range{1, 10000}},
      {"mocap_min_rate_hz", &Config::mocap_min_rate_hz, Range{1, 1000}},
      {"mocap_max_rate_hz", &Config::mocap_max_rate_hz, Range{1, 1000}},
      {"takeoff_height_m", &Config::takeoff_height_m, Range{0.1, 10}},
      {"takeoff_tolerance_m", &Config::takeoff_tolerance_m, Range{0.01, 1}},
      {"land_speed_mps", &Config::land_speed_mps, Range{0.05, 2}},
      {"landed_height_m", &Config::landed_height_m, Range{0.01, 1}},
      {"landed_speed_mps", &Config::landed_speed_mps, Range{0.01, 1}},
      {"landed_time_s", &Config::landed_time_s, Range{0, 10}},
      {"blind_descent_speed_mps", &Config::blind_descent_speed_mps, Range{0.05, 1}},
      {"blind_landing_margin_s", &Config::blind_landing_margin_s, Range{0, 30}},
      {"deadline_window_s", &Config::deadline_window_s, Range{0.01, 600}},
      {"ahrs_hold_ms", &Config::ahrs_hold_ms, Range{1, 60000}},
      {"ahrs_land_ms", &Config::ahrs_land_ms, Range{1, 60000}},
      {"fc_lost_ms", &Config::fc_lost_ms, Range{1, 600000}},
  }};
  return keys;
}

const std::array<config::IntegerKey<Config>, 2>& Config::integer_keys() {
  using config::Range;
  static const std::array<config::IntegerKey<Config>, 2> keys{{
      config::integer_key<&Config::deadline_miss_limit>("deadline_miss_limit", Range{0, 100000}),
      config::integer_key<&Config::deadline_land_windows>("deadline_land_windows", Range{1, 600}),
  }};
  return keys;
}

StateMachine::StateMachine(const Config& config) : cfg_(config) {
  // Each key's range first (the table the loader reads through), then the rules between keys.
  try {
    config::check_numbers(cfg_, Config::number_keys());
    config::check_numbers(cfg_, Config::integer_keys());
  } catch (const config::KeyError& e) {
    throw std::invalid_argument(std::string("flight::Config.") + e.what());
  }
  // Keys outside the table.
  require(std::isfinite(cfg_.geofence_hold_s) && cfg_.geofence_hold_s >= 0.0, "geofence_hold_s", "must be >= 0");
  require(positive(cfg_.ahrs_late_ms), "ahrs_late_ms", "must be > 0");
  // The rules between keys.
  require(cfg_.mocap_lost_ms > cfg_.mocap_stale_ms, "mocap_lost_ms", "must be > mocap_stale_ms");
  require(cfg_.mocap_max_rate_hz > cfg_.mocap_min_rate_hz, "mocap_max_rate_hz", "must be > mocap_min_rate_hz");
  require(cfg_.geofence_min_W_m.allFinite() && cfg_.geofence_max_W_m.allFinite() &&
              (cfg_.geofence_max_W_m.array() > cfg_.geofence_min_W_m.array()).all(),
          "geofence_max_W_m", "must be finite and > geofence_min_W_m on every axis");
  require(cfg_.ahrs_hold_ms > cfg_.ahrs_late_ms, "ahrs_hold_ms", "must be > ahrs_late_ms");
  require(cfg_.ahrs_land_ms > cfg_.ahrs_hold_ms, "ahrs_land_ms", "must be > ahrs_hold_ms");
  require(cfg_.fc_lost_ms >= cfg_.ahrs_land_ms, "fc_lost_ms", "must be >= ahrs_land_ms");
}

bool StateMachine::flying() const noexcept {
  switch (out_.state) {
    case State::kTakeoff:
    case State::kHold:
    case State::kMission:
    case State::kLand:
      return true;
    default:
      return false;
  }
}

bool StateMachine::inside_fence(const Eigen::Vector3d& p) const noexcept {
  return (p.array() >= cfg_.geofence_min_W_m.array()).all() &&
         (p.array() <= cfg_.geofence_max_W_m.array()).all();
}

bool StateMachine::mocap_fresh(const Inputs& in) const noexcept {
  return in.mocap_received && static_cast<double>(in.mocap_age_ns) <= cfg_.mocap_stale_ms * kNsPerMs &&
         in.pos_W_m.allFinite() && in.vel_W_mps.allFinite();
}

Reason StateMachine::preflight(const Inputs& in) const noexcept {
  if (!in.mocap_received) return Reason::kRejectMocapNever;
  if (!mocap_fresh(in)) return Reason::kRejectMocapStale;
  if (!(in.mocap_rate_hz >= cfg_.mocap_min_rate_hz && in.mocap_rate_hz <= cfg_.mocap_max_rate_hz)) {
    return Reason::kRejectMocapRate;
  }
  if (!in.attitude_online) return Reason::kRejectAttitudeOffline;
  if (!in.escs_online) return Reason::kRejectEscOffline;
  if (!in.escs_healthy) return Reason::kRejectEscUnhealthy;
  if (!inside_fence(in.pos_W_m)) return Reason::kRejectOutsideGeofence;
  return Reason::kNone;
}

std::size_t Output::transitions_since(std::uint32_t seen, std::span<Transition> out) const noexcept {
  const std::uint32_t fresh = transitions - seen;  // unsigned: a wrapped counter still counts
  const std::uint32_t kept = std::min<std::uint32_t>(fresh, static_cast<std::uint32_t>(kRecent));
  std::size_t n = 0;
  for (std::uint32_t k = transitions - kept; k != transitions && n < out.size(); ++k) out[n++] = recent[k % kRecent];
  return n;
}

void StateMachine::record(const Transition& t) noexcept {
  out_.last = t;
  out_.recent[out_.transitions % Output::kRecent] = t;
  ++out_.transitions;
}

void StateMachine::go(State to, Reason why, std::int64_t now_ns) noexcept {
  record(Transition{out_.state, to, why, now_ns});
  out_.state = to;
  landed_since_ns_ = -1;
  switch (to) {
    case State::kDisarmed:
    case State::kKilled:
      out_.action = Action::kMotorsOff;
      out_.target = Target::kNone;
      break;
    case State::kArmed:
      out_.action = Action::kIdle;
      out_.target = Target::kNone;
      break;
    default:
      break;
  }
}

void StateMachine::set_track(Target t, const Eigen::Vector3d& point) noexcept {
  // While descending level on stale mocap the new target waits for the position to return.
  if (out_.action == Action::kLevelDescend) {
    saved_action_ = Action::kTrack;
  } else {
    out_.action = Action::kTrack;
  }
  out_.target = t;
  out_.point_W_m = point;
}

bool StateMachine::grade_ahrs(const Inputs& in, bool mocap_lost) noexcept {
  const bool never = in.ahrs_age_ns < 0;
  const double age_ms = never ? 0.0 : static_cast<double>(in.ahrs_age_ns) / kNsPerMs;
  const auto older_than = [&](double ms) { return never || age_ms > ms; };
  // Nothing can control the vehicle: in attitude mode the flight controller is silent on both
  // its streams, on a bus lfcd hears (its silence counts from the later of its last
  // ahrs.Solution and the last step without the ESCs' reports: a whole bus unheard, by a link
  // down or a flood drowning every frame, says nothing of the FC, which flies on by its own
  // failsafe); in motors mode neither the ahrs.Solution nor mocap tells the attitude.
  const bool bus_heard_long =
      bus_unheard_ns_ < 0 || static_cast<double>(in.now_ns - bus_unheard_ns_) > cfg_.fc_lost_ms * kNsPerMs;
  const bool nothing = cfg_.attitude_by_fc ? !in.fc_node_online && older_than(cfg_.fc_lost_ms) && bus_heard_long
                                           : !in.attitude_online && mocap_lost;
  if (nothing) {
    out_.failsafe = Failsafe::kAttitudeOffline;
    go(State::kDisarmed, Reason::kAttitudeOffline, in.now_ns);
    return true;
  }
  const bool late = older_than(cfg_.ahrs_late_ms);
  if (late && !out_.ahrs_late) ++out_.ahrs_late_events;
  out_.ahrs_late = late;
  const Eigen::Vector3d here = mocap_fresh(in) ? in.pos_W_m : last_pos_W_m_;
  if (older_than(cfg_.ahrs_land_ms)) {
    if (out_.state != State::kLand) {
      out_.failsafe = Failsafe::kAhrsLate;
      go(State::kLand, cfg_.attitude_by_fc ? Reason::kAhrsLostLand : Reason::kAhrsLostMocapLand, in.now_ns);
      set_track(Target::kLand, Eigen::Vector3d(here.x(), here.y(), out_.ground_z_m));
    }
  } else if (older_than(cfg_.ahrs_hold_ms)) {
    if ((out_.state == State::kTakeoff || out_.state == State::kMission) && out_.failsafe != Failsafe::kAhrsLate) {
      out_.failsafe = Failsafe::kAhrsLate;
      go(State::kHold, cfg_.attitude_by_fc ? Reason::kAhrsLateHold : Reason::kAhrsLateMocapHold, in.now_ns);
      set_track(Target::kHold, here);
    }
  } else if (!late && out_.failsafe == Failsafe::kAhrsLate && out_.state == State::kHold) {
    out_.failsafe = Failsafe::kNone;  // back: the operator may resume the mission
  }
  return false;
}

void StateMachine::start_blind_landing(const Inputs& in) noexcept {
  const double height_m = have_last_pos_ ? std::max(0.0, last_pos_W_m_.z() - out_.ground_z_m) : 0.0;
  const double seconds = height_m / cfg_.blind_descent_speed_mps + cfg_.blind_landing_margin_s;
  blind_until_ns_ = in.now_ns + static_cast<std::int64_t>(seconds * kNsPerS);
  out_.failsafe = Failsafe::kMocapLost;
  out_.action = Action::kLevelDescend;
  out_.target = Target::kNone;
  go(State::kLand, Reason::kMocapLost, in.now_ns);
}

void StateMachine::update_deadline_window(const Inputs& in) noexcept {
  const auto window_ns = static_cast<std::int64_t>(cfg_.deadline_window_s * kNsPerS);
  bool restarted = false;  // a monitor's count went back (a new run): start over
  for (std::size_t i = 0; i < kMaxLoops; ++i) restarted = restarted || in.loop_misses[i] < window_start_misses_[i];
  if (window_start_ns_ < 0 || restarted) {
    window_start_ns_ = in.now_ns;
    window_start_misses_ = in.loop_misses;
    window_over_ = false;
    burst_streak_ = 0;
  }
  std::uint64_t worst = 0;  // the worst loop's misses in this window
  for (std::size_t i = 0; i < kMaxLoops; ++i) worst = std::max(worst, in.loop_misses[i] - window_start_misses_[i]);
  if (!window_over_ && worst > cfg_.deadline_miss_limit) {
    window_over_ = true;
    ++out_.deadline_bursts;
    if (++burst_streak_ >= cfg_.deadline_land_windows) deadline_tripped_ = true;
  }
  if (in.now_ns - window_start_ns_ >= window_ns) {
    if (!window_over_) burst_streak_ = 0;
    window_start_ns_ = in.now_ns;
    window_start_misses_ = in.loop_misses;
    window_over_ = false;
  }
}

CommandResult StateMachine::command(Command c, const Inputs& in) noexcept {
  const auto reject = [](Reason r) { return CommandResult{false, r}; };
  const auto accept = [](Reason r) { return CommandResult{true, r}; };
  const State s = out_.state;
  switch (c) {
    case Command::kKill:
      if (s != State::kKilled) go(State::kKilled, Reason::kKillCommand, in.now_ns);
      return accept(Reason::kKillCommand);

    case Command::kArm: {
      if (s == State::kKilled) return reject(Reason::kRejectKilled);
      if (s != State::kDisarmed) return reject(Reason::kRejectNotDisarmed);
      const Reason why = preflight(in);
      if (why != Reason::kNone) return reject(why);
      out_.failsafe = Failsafe::kNone;
      out_.ground_z_m = in.pos_W_m.z();
      deadline_tripped_ = false;
      window_start_ns_ = -1;
      go(State::kArmed, Reason::kArmCommand, in.now_ns);
      return accept(Reason::kArmCommand);
    }

    case Command::kDisarm:
      if (s == State::kDisarmed) return reject(Reason::kRejectAlreadyInState);
      if (s != State::kArmed && s != State::kKilled) return reject(Reason::kRejectFlying);
      go(State::kDisarmed, Reason::kDisarmCommand, in.now_ns);
      return accept(Reason::kDisarmCommand);

    case Command::kTakeoff: {
      if (s == State::kKilled) return reject(Reason::kRejectKilled);
      if (flying()) return reject(Reason::kRejectFlying);
      if (s != State::kArmed) return reject(Reason::kRejectNotArmed);
      const Reason why = preflight(in);
      if (why != Reason::kNone) return reject(why);
      out_.ground_z_m = in.pos_W_m.z();
      go(State::kTakeoff, Reason::kTakeoffCommand, in.now_ns);
      set_track(Target::kTakeoff,
                Eigen::Vector3d(in.pos_W_m.x(), in.pos_W_m.y(), out_.ground_z_m + cfg_.takeoff_height_m));
      return accept(Reason::kTakeoffCommand);
    }

    case Command::kHold:
      if (s == State::kKilled) return reject(Reason::kRejectKilled);
      if (!flying()) return reject(Reason::kRejectNotFlying);
      if (s == State::kHold) return reject(Reason::kRejectAlreadyInState);
      if (out_.failsafe != Failsafe::kNone) return reject(Reason::kRejectFailsafeActive);
      if (!mocap_fresh(in)) return reject(Reason::kRejectMocapStale);
      go(State::kHold, Reason::kHoldCommand, in.now_ns);
      set_track(Target::kHold, in.pos_W_m);
      return accept(Reason::kHoldCommand);

    case Command::kMission:
      if (s == State::kKilled) return reject(Reason::kRejectKilled);
      if (!flying()) return reject(Reason::kRejectNotFlying);
      if (s == State::kMission) return reject(Reason::kRejectAlreadyInState);
      if (s != State::kHold) return reject(Reason::kRejectNotHolding);
      if (out_.failsafe != Failsafe::kNone) return reject(Reason::kRejectFailsafeActive);
      if (!mocap_fresh(in)) return reject(Reason::kRejectMocapStale);
      if (!in.mission_loaded) return reject(Reason::kRejectNoMission);
      go(State::kMission, Reason::kMissionCommand, in.now_ns);
      set_track(Target::kMission, in.pos_W_m);
      return accept(Reason::kMissionCommand);

    case Command::kLand:
      if (s == State::kKilled) return reject(Reason::kRejectKilled);
      if (!flying()) return reject(Reason::kRejectNotFlying);
      if (s == State::kLand) return reject(Reason::kRejectAlreadyInState);
      {
        const Eigen::Vector3d p = mocap_fresh(in) ? in.pos_W_m : last_pos_W_m_;
        go(State::kLand, Reason::kLandCommand, in.now_ns);
        set_track(Target::kLand, Eigen::Vector3d(p.x(), p.y(), out_.ground_z_m));
      }
      return accept(Reason::kLandCommand);
  }
  return reject(Reason::kRejectUnknownCommand);
}

const Output& StateMachine::step(const Inputs& in) noexcept {
  const bool fresh = mocap_fresh(in);
  if (fresh) {
    last_pos_W_m_ = in.pos_W_m;
    have_last_pos_ = true;
  }
  update_deadline_window(in);
  if (!in.escs_online) bus_unheard_ns_ = in.now_ns;
  const bool lost =
      !in.mocap_received || (!fresh && static_cast<double>(in.mocap_age_ns) > cfg_.mocap_lost_ms * kNsPerMs);
  const bool escs_ok = in.escs_online && in.escs_healthy;

  if (out_.state == State::kArmed) {
    if (!in.attitude_online) {
      out_.failsafe = Failsafe::kAttitudeOffline;
      go(State::kDisarmed, Reason::kAttitudeOffline, in.now_ns);
    } else if (!escs_ok) {
      out_.failsafe = Failsafe::kEscFailure;
      go(State::kDisarmed, Reason::kEscFailureStop, in.now_ns);
    } else if (lost) {
      out_.failsafe = Failsafe::kMocapLost;
      go(State::kDisarmed, Reason::kMocapLost, in.now_ns);
    }
    return out_;
  }
  if (!flying()) return out_;

  // 1. The attitude source, graded on the age of the last ahrs.Solution (in motors mode lfcd's
  // attitude loop flies on the mocap orientation meanwhile); nothing controllable: stop.
  if (grade_ahrs(in, lost)) return out_;
  // 2. ESCs.
  if (!escs_ok) {
    if (cfg_.esc_failure_action == EscFailureAction::kStop) {
      out_.failsafe = Failsafe::kEscFailure;
      go(State::kDisarmed, Reason::kEscFailureStop, in.now_ns);
      return out_;
    }
    if (out_.failsafe != Failsafe::kEscFailure && out_.state != State::kLand) {
      out_.failsafe = Failsafe::kEscFailure;
      go(State::kLand, Reason::kEscFailureLand, in.now_ns);
      set_track(Target::kLand, Eigen::Vector3d(last_pos_W_m_.x(), last_pos_W_m_.y(), out_.ground_z_m));
    }
  }
  // 3. Mocap freshness.
  if (out_.action == Action::kLevelDescend && out_.failsafe == Failsafe::kMocapLost) {
    if (fresh) {
      // Position is back during a blind landing: finish the landing under position control.
      record(Transition{out_.state, out_.state, Reason::kMocapRecovered, in.now_ns});
      out_.action = Action::kTrack;
      set_track(Target::kLand, Eigen::Vector3d(in.pos_W_m.x(), in.pos_W_m.y(), out_.ground_z_m));
    } else if (in.now_ns >= blind_until_ns_) {
      go(State::kDisarmed, Reason::kBlindLandingComplete, in.now_ns);
      return out_;
    } else {
      return out_;
    }
  } else if (lost) {
    start_blind_landing(in);
    return out_;
  } else if (!fresh) {
    if (out_.action != Action::kLevelDescend) {
      saved_action_ = out_.action;
      saved_failsafe_ = out_.failsafe;
      out_.failsafe = Failsafe::kMocapStale;
      out_.action = Action::kLevelDescend;
      record(Transition{out_.state, out_.state, Reason::kMocapStale, in.now_ns});
    }
    return out_;
  } else if (out_.failsafe == Failsafe::kMocapStale) {
    out_.failsafe = saved_failsafe_;
    out_.action = saved_action_;
    record(Transition{out_.state, out_.state, Reason::kMocapRecovered, in.now_ns});
  }
  // From here on the position is fresh.
  // 4. Deadline misses.
  if (deadline_tripped_ && out_.state != State::kLand) {
    out_.failsafe = Failsafe::kDeadlineMisses;
    go(State::kLand, Reason::kDeadlineMisses, in.now_ns);
    set_track(Target::kLand, Eigen::Vector3d(in.pos_W_m.x(), in.pos_W_m.y(), out_.ground_z_m));
  }
  // 5. Geofence.
  if (out_.state != State::kLand) {
    if (out_.failsafe != Failsafe::kGeofence && !inside_fence(in.pos_W_m)) {
      out_.failsafe = Failsafe::kGeofence;
      fence_hold_until_ns_ = in.now_ns + static_cast<std::int64_t>(cfg_.geofence_hold_s * kNsPerS);
      const Eigen::Vector3d fence_point = in.pos_W_m.cwiseMax(cfg_.geofence_min_W_m).cwiseMin(cfg_.geofence_max_W_m);
      go(State::kHold, Reason::kGeofenceBreach, in.now_ns);
      set_track(Target::kHold, fence_point);
    } else if (out_.failsafe == Failsafe::kGeofence && in.now_ns >= fence_hold_until_ns_) {
      const Eigen::Vector3d fence_point = out_.point_W_m;
      go(State::kLand, Reason::kGeofenceHoldElapsed, in.now_ns);
      set_track(Target::kLand, Eigen::Vector3d(fence_point.x(), fence_point.y(), out_.ground_z_m));
    }
  }
  // 6. Progress.
  switch (out_.state) {
    case State::kTakeoff:
      if (std::abs(in.pos_W_m.z() - out_.point_W_m.z()) <= cfg_.takeoff_tolerance_m) {
        const Eigen::Vector3d p = out_.point_W_m;
        go(State::kHold, Reason::kTakeoffReached, in.now_ns);
        set_track(Target::kHold, p);
      }
      break;
    case State::kMission:
      if (in.mission_complete) {
        go(State::kHold, Reason::kMissionComplete, in.now_ns);
        set_track(Target::kHold, in.pos_W_m);
      }
      break;
    case State::kLand: {
      const bool low = in.pos_W_m.z() - out_.ground_z_m <= cfg_.landed_height_m;
      const bool still = in.vel_W_mps.norm() <= cfg_.landed_speed_mps;
      if (low && still) {
        if (landed_since_ns_ < 0) landed_since_ns_ = in.now_ns;
        if (static_cast<double>(in.now_ns - landed_since_ns_) >= cfg_.landed_time_s * kNsPerS) {
          go(State::kDisarmed, Reason::kLanded, in.now_ns);
        }
      } else {
        landed_since_ns_ = -1;
      }
      break;
    }
    default:
      break;
  }
  return out_;
}

}  // namespace lfc::flight
