#include "lfc/scenario/runner.hpp"

#include "lfc/common/attitude.hpp"
#include "lfc/common/json.hpp"
#include "lfc/mocap/filter.hpp"
#include "lfc/model/mixer.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <ctime>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <numbers>
#include <ostream>
#include <span>
#include <string>
#include <vector>

namespace lfc::scenario {
namespace {

void put(std::string& line, double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, ",%.6f", v);
  line += buf;
}

void put3(std::string& line, const Eigen::Vector3d& v) {
  for (int i = 0; i < 3; ++i) put(line, v[i]);
}

// CPU time of this thread: the speed on one core, whatever else the machine is doing.
double thread_cpu_s() {
  timespec ts{};
  ::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// Deterministic on every platform (the standard distributions are not): splitmix64 and
// Box-Muller.
class Noise {
 public:
  explicit Noise(std::uint64_t seed) : state_(seed) {}
  double uniform() noexcept {  // in (0, 1)
    std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    z ^= z >> 31;
    return (static_cast<double>(z >> 11) + 0.5) * 0x1.0p-53;
  }
  double gaussian() noexcept {
    return std::sqrt(-2.0 * std::log(uniform())) * std::cos(2.0 * std::numbers::pi * uniform());
  }

 private:
  std::uint64_t state_;
};

// The mocap as the daemon sees it (Sensing): poses captured at the mocap rate, delayed, noisy,
// through the daemon's own MocapProcessor. A fixed ring: no allocation in the loop.
class SensedMocap {
 public:
  SensedMocap(const Sensing& s, const Eigen::Vector3d& start_W_m)
      : s_(s), noise_(s.seed), processor_(mocap::MocapConfig{}) {
    state_.pos_W_m = arr(start_W_m);
  }

  /// At plant time t: captures what is due, delivers what has arrived.
  void advance(double t, const model::QuadState& x) noexcept {
    while (next_capture_s_ <= t + 1e-12 && count_ < ring_.size()) {
      Pending& p = ring_[(head_ + count_) % ring_.size()];
      p.capture_s = next_capture_s_;
      p.receive_s = next_capture_s_ + 1e-3 * (s_.mocap_latency_ms + s_.mocap_jitter_ms * noise_.uniform());
      const Eigen::Vector3d n(noise_.gaussian(), noise_.gaussian(), noise_.gaussian());
      p.pos_W_m = x.pos_W_m + s_.mocap_noise_m * n;
      p.q = x.q_WB;
      ++count_;
      next_capture_s_ += 1.0 / s_.mocap_rate_hz;
    }
    // In order: a sample is not overtaken by a later one with less jitter.
    while (count_ > 0 && ring_[head_].receive_s <= t + 1e-12) {
      const Pending& p = ring_[head_];
      mocap::RawPose raw;
      raw.pos_m = p.pos_W_m;
      raw.q = p.q;
      raw.capture_realtime_ns = ns(p.capture_s);
      raw.receive_mono_ns = ns(t);
      raw.receive_realtime_ns = ns(t);
      if (processor_.process(raw, state_) == mocap::MocapVerdict::Accepted) ++accepted_;
      head_ = (head_ + 1) % ring_.size();
      --count_;
    }
  }

  /// What the loops see: the latest accepted sample (the start point before the first).
  [[nodiscard]] guidance::VehicleSample vehicle() const noexcept {
    return {eig(state_.pos_W_m), state_.vel_valid ? eig(state_.vel_W_mps) : Eigen::Vector3d::Zero()};
  }
  [[nodiscard]] std::uint64_t accepted() const noexcept { return accepted_; }

 private:
  struct Pending {
    double capture_s = 0.0;
    double receive_s = 0.0;
    Eigen::Vector3d pos_W_m = Eigen::Vector3d::Zero();
    Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  };
  static std::int64_t ns(double t_s) noexcept { return std::llround(t_s * 1e9) + 1'000'000'000LL; }

  Sensing s_;
  Noise noise_;
  mocap::MocapProcessor processor_;
  MocapState state_{};
  std::array<Pending, 256> ring_{};  // 140 ms at 500 Hz: more than latency + jitter allow
  std::size_t head_ = 0;
  std::size_t count_ = 0;
  double next_capture_s_ = 0.0;
  std::uint64_t accepted_ = 0;
};

// One vehicle of a run: its plant, the daemon's loops, what it sees, and its metrics. Runner
// flies one, FleetRunner several in lockstep; the order of operations per plant step is the
// same for both (sense, control at 100 Hz, measure, log, then attitude, mixer and plant).
class Agent {
 public:
  Agent(const Scenario& sc, const model::VehicleParams& vehicle, const Eigen::Vector3d& start_W_m)
      : sc_(sc),
        vehicle_(vehicle),
        plant_(vehicle),
        mixer_(vehicle),
        position_(sc.gains.position, vehicle),
        attitude_(sc.gains.attitude, vehicle),
        lfc_(sc.gains.lfc, vehicle.body_radius_m),
        sensed_(sc.sensing, start_W_m) {
    plant_.reset_hover(start_W_m);
    lfc_.reset(start_W_m);
    const std::size_t n_obs = sc.obstacles.size();
    sum_.name = sc.name;
    sum_.duration_s = sc.duration_s;
    sum_.body_radius_m = vehicle.body_radius_m;
    sum_.min_clearance_m = std::numeric_limits<double>::infinity();
    sum_.obstacles.resize(n_obs);
    for (std::size_t m = 0; m < n_obs; ++m) {
      const auto o = sc.obstacles[m].sample(0.0);
      sum_.obstacles[m].min_clearance_m = std::numeric_limits<double>::infinity();
      sum_.obstacles[m].radius_m = o.radius_m;
      sum_.obstacles[m].zone_radius_m = o.zone_radius_m;
    }
    swing_leader_in_.assign(n_obs, 1);
    swing_vehicle_in_.assign(n_obs, 1);
    swing_lo_.assign(n_obs, std::numeric_limits<double>::infinity());
    swing_hi_.assign(n_obs, -std::numeric_limits<double>::infinity());
    swing_from_s_ = sc.duration_s - Runner::kSwingWindow_s;
    line_.reserve(512);
  }

  static std::string csv_header(std::size_t n_obs) {
    std::string h = "t_s,ideal_x_m,ideal_y_m,ideal_z_m,ref_x_m,ref_y_m,ref_z_m,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,"
                    "roll_rad,pitch_rad,yaw_rad,vob_x_mps,vob_y_mps,vob_z_mps";
    for (std::size_t m = 0; m < n_obs; ++m) {
      const std::string k = "obs" + std::to_string(m);
      h += "," + k + "_x_m," + k + "_y_m," + k + "_z_m";
    }
    return h + ",motor0,motor1,motor2,motor3\n";
  }

  void sense(double t) noexcept {
    if (sc_.sensing.enabled) sensed_.advance(t, plant_.state());
  }
  /// What the loops see: the sensed state, or the truth without sensing.
  [[nodiscard]] guidance::VehicleSample seen() const noexcept {
    const model::QuadState& x = plant_.state();
    return sc_.sensing.enabled ? sensed_.vehicle() : guidance::VehicleSample{x.pos_W_m, x.vel_W_mps};
  }
  /// The 100 Hz step: the generator (alone, or as a fleet's vehicle), then the position loop.
  void control(const guidance::TrajectorySample& leader, std::span<const guidance::ObstacleState> obs,
               const guidance::Fleet* fleet, double dt_ctrl) noexcept {
    const guidance::VehicleSample vs = seen();
    const Status st = fleet != nullptr ? lfc_.step(leader, vs, obs, *fleet, dt_ctrl) : lfc_.step(leader, vs, obs, dt_ctrl);
    if (st != Status::ok) ++sum_.rejected_steps;
    if (lfc_.state().barrier_active > 0) ++sum_.barrier_steps;
    if (lfc_.state().overrun_obstacles > 0) ++sum_.overrun_steps;
    const guidance::LfcOutput& r = lfc_.output();
    const control::PositionSetpoint sp{r.pos_W_m, r.vel_W_mps, r.acc_W_mps2, 0.0};
    if (position_.update(sp, vs.pos_W_m, vs.vel_W_mps, dt_ctrl) != Status::ok) ++sum_.rejected_steps;
  }
  /// The metrics at every plant step, against this vehicle's ideal reference (ideal_W_m).
  /// Returns whether a detection zone holds the ideal reference.
  bool measure(double t, const Eigen::Vector3d& ideal_W_m, const std::vector<guidance::ObstacleState>& obs) noexcept {
    const model::QuadState& x = plant_.state();
    const double err = (x.pos_W_m - ideal_W_m).norm();
    bool in_zone = false;
    for (std::size_t m = 0; m < obs.size(); ++m) {
      const double c = obs[m].clearance_m(x.pos_W_m);
      if (c < sum_.obstacles[m].min_clearance_m) {
        sum_.obstacles[m].min_clearance_m = c;
        sum_.obstacles[m].time_of_min_s = t;
        sum_.obstacles[m].pos_at_min_W_m = obs[m].pos_W_m;
      }
      sum_.min_clearance_m = std::min(sum_.min_clearance_m, c);
      in_zone = in_zone || obs[m].zone_contains(ideal_W_m);
      if (t >= swing_from_s_) {
        swing_leader_in_[m] = static_cast<char>(swing_leader_in_[m] != 0 && obs[m].zone_contains(ideal_W_m));
        swing_vehicle_in_[m] = static_cast<char>(swing_vehicle_in_[m] != 0 && obs[m].zone_contains(x.pos_W_m));
        swing_lo_[m] = std::min(swing_lo_[m], c);
        swing_hi_[m] = std::max(swing_hi_[m], c);
      }
    }
    if (in_zone) sum_.zone_exit_time_s = t;
    if (err > Runner::kBackWithin_m) last_big_error_s_ = t;
    sum_.max_deviation_m = std::max(sum_.max_deviation_m, err);
    if (!in_zone && t >= Runner::kWarmup_s) {
      sq_err_ += err * err;
      ++rms_count_;
    }
    // z component of z_B in W: 1 - 2 (qx^2 + qy^2)
    min_cos_tilt_ = std::min(min_cos_tilt_, 1.0 - 2.0 * (x.q_WB.x() * x.q_WB.x() + x.q_WB.y() * x.q_WB.y()));
    sum_.finite = sum_.finite && finite(x.pos_W_m) && finite(x.vel_W_mps) && finite(x.q_WB.coeffs());
    return in_zone;
  }
  void log_row(std::ostream& csv, double t, const Eigen::Vector3d& ideal_W_m,
               const std::vector<guidance::ObstacleState>& obs) {
    const model::QuadState& x = plant_.state();
    const EulerZyx e = euler_zyx(x.q_WB);
    line_.clear();
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3f", t);
    line_ += buf;
    put3(line_, ideal_W_m);
    put3(line_, lfc_.output().pos_W_m);
    put3(line_, x.pos_W_m);
    put3(line_, x.vel_W_mps);
    put(line_, e.roll_rad);
    put(line_, e.pitch_rad);
    put(line_, e.yaw_rad);
    put3(line_, lfc_.state().v_ob_W_mps);
    for (const auto& o : obs) put3(line_, o.pos_W_m);
    for (double c : mix_.command) put(line_, c);
    line_ += '\n';
    csv << line_;
  }
  /// Attitude loop, mixer and plant over one physics step.
  void physics(double t, double dt) noexcept {
    const model::QuadState& x = plant_.state();
    const control::PositionOutput& po = position_.output();
    if (attitude_.update(x.q_WB, x.omega_B_radps, po.q_WB_desired, dt) != Status::ok) ++sum_.rejected_steps;
    if (mixer_.mix(po.thrust_N, attitude_.torque_B_Nm(), mix_) != Status::ok) ++sum_.rejected_steps;
    if (mix_.saturated) ++sat_count_;
    for (double c : mix_.command) sum_.finite = sum_.finite && finite(c);
    plant_.set_disturbance(sc_.disturbance.at(t));
    if (plant_.step(mix_.command, dt) != Status::ok) ++sum_.rejected_steps;
  }
  Summary finish(const Eigen::Vector3d& ideal_W_m, long steps) {
    for (std::size_t m = 0; m < swing_lo_.size(); ++m) {
      const bool held = swing_leader_in_[m] != 0 || swing_vehicle_in_[m] != 0;
      if (held && swing_hi_[m] >= swing_lo_[m]) sum_.swing_m = std::max(sum_.swing_m, swing_hi_[m] - swing_lo_[m]);
    }
    sum_.max_tilt_deg = std::acos(std::clamp(min_cos_tilt_, -1.0, 1.0)) * 180.0 / std::numbers::pi;
    sum_.final_error_m = (plant_.state().pos_W_m - ideal_W_m).norm();
    sum_.rms_tracking_error_m = rms_count_ > 0 ? std::sqrt(sq_err_ / static_cast<double>(rms_count_)) : 0.0;
    sum_.collision = sum_.min_clearance_m < vehicle_.body_radius_m;
    sum_.recovered = sum_.final_error_m <= Runner::kBackWithin_m;
    if (sum_.zone_exit_time_s >= 0.0) sum_.recovery_time_s = std::max(0.0, last_big_error_s_ - sum_.zone_exit_time_s);
    sum_.motor_saturation_fraction = static_cast<double>(sat_count_) / static_cast<double>(std::max(steps, 1L));
    return sum_;
  }

  [[nodiscard]] const model::QuadState& state() const noexcept { return plant_.state(); }
  [[nodiscard]] const model::VehicleParams& vehicle() const noexcept { return vehicle_; }
  [[nodiscard]] const guidance::LfcGenerator& lfc() const noexcept { return lfc_; }

 private:
  const Scenario& sc_;
  model::VehicleParams vehicle_;
  model::Quadrotor plant_;
  model::Mixer mixer_;
  control::PositionController position_;
  control::AttitudeController attitude_;
  guidance::LfcGenerator lfc_;
  SensedMocap sensed_;
  model::MixerOutput mix_;
  Summary sum_;
  double sq_err_ = 0.0;
  long rms_count_ = 0;
  long sat_count_ = 0;
  double last_big_error_s_ = -1.0;
  double min_cos_tilt_ = 1.0;
  // Per obstacle over the swing window: whether its zone held the leader or the vehicle
  // throughout, and the range of the vehicle's clearance to it.
  std::vector<char> swing_leader_in_, swing_vehicle_in_;
  std::vector<double> swing_lo_, swing_hi_;
  double swing_from_s_ = 0.0;
  std::string line_;
};

}  // namespace

Runner::Runner(const Scenario& scenario) : sc_(scenario) {}

Summary Runner::run(std::ostream* csv) {
  const double cpu_start_s = thread_cpu_s();
  const double dt = 1.0 / kPhysicsRate_hz;
  const double dt_ctrl = dt * kControlDivider;
  Agent agent(sc_, sc_.vehicle, sc_.initial_pos_W_m);
  const std::size_t n_obs = sc_.obstacles.size();
  std::vector<guidance::ObstacleState> obs(n_obs);
  if (csv != nullptr) *csv << Agent::csv_header(n_obs);

  const long steps = std::lround(sc_.duration_s * kPhysicsRate_hz);
  guidance::TrajectorySample leader = sc_.reference.sample(0.0);
  for (long k = 0; k <= steps; ++k) {
    const double t = static_cast<double>(k) * dt;
    leader = sc_.reference.sample(t);
    for (std::size_t m = 0; m < n_obs; ++m) obs[m] = sc_.obstacles[m].sample(t);
    agent.sense(t);
    if (k % kControlDivider == 0) agent.control(leader, obs, nullptr, dt_ctrl);
    (void)agent.measure(t, leader.pos_W_m, obs);
    if (csv != nullptr && k % kLogDivider == 0) agent.log_row(*csv, t, leader.pos_W_m, obs);
    if (k == steps) break;
    agent.physics(t, dt);
  }
  Summary sum = agent.finish(leader.pos_W_m, steps);
  const double cpu_s = thread_cpu_s() - cpu_start_s;
  sum.realtime_factor = cpu_s > 0.0 ? sc_.duration_s / cpu_s : 0.0;
  return sum;
}

FleetRunner::FleetRunner(const Scenario& scenario) : sc_(scenario) {}

FleetSummary FleetRunner::run(std::span<std::ostream* const> csvs) {
  const double cpu_start_s = thread_cpu_s();
  const double dt = 1.0 / Runner::kPhysicsRate_hz;
  const double dt_ctrl = dt * Runner::kControlDivider;
  const FleetSpec& spec = *sc_.fleet;
  const std::size_t n = spec.vehicles.size();
  std::vector<std::unique_ptr<Agent>> agents;
  for (const FleetVehicle& v : spec.vehicles) agents.push_back(std::make_unique<Agent>(sc_, v.vehicle, v.start_W_m));
  const std::size_t n_obs = sc_.obstacles.size();
  std::vector<guidance::ObstacleState> obs(n_obs);
  for (std::size_t i = 0; i < n && i < csvs.size(); ++i) {
    if (csvs[i] != nullptr) *csvs[i] << Agent::csv_header(n_obs);
  }
  FleetSummary fs;
  fs.name = sc_.name;
  fs.duration_s = sc_.duration_s;
  fs.graph = to_string(spec.graph);
  fs.min_inter_vehicle_distance_m = std::numeric_limits<double>::infinity();
  fs.min_inter_vehicle_margin_m = std::numeric_limits<double>::infinity();
  std::vector<guidance::FleetMember> members(n);
  std::vector<guidance::FleetMember> others(n > 0 ? n - 1 : 0);
  std::vector<char> stopped(n, 0), in_zone(n, 0);
  std::vector<Eigen::Vector3d> hold(n, Eigen::Vector3d::Zero()), ideal(n, Eigen::Vector3d::Zero());
  const guidance::LfcConfig& lc = sc_.gains.lfc;
  double sq_err = 0.0, all_sq_err = 0.0;  // from the formation's acquisition on; from the warm-up on
  long err_count = 0, all_err_count = 0;
  fs.formation_acquired_s = -1.0;

  const long steps = std::lround(sc_.duration_s * Runner::kPhysicsRate_hz);
  for (long k = 0; k <= steps; ++k) {
    const double t = static_cast<double>(k) * dt;
    const guidance::TrajectorySample leader = sc_.reference.sample(t);
    for (std::size_t m = 0; m < n_obs; ++m) obs[m] = sc_.obstacles[m].sample(t);
    for (std::size_t i = 0; i < n; ++i) {
      const FleetVehicle& v = spec.vehicles[i];
      if (stopped[i] == 0 && v.stop_s >= 0.0 && t >= v.stop_s) {
        stopped[i] = 1;
        hold[i] = agents[i]->state().pos_W_m;
      }
      ideal[i] = stopped[i] != 0 ? hold[i] : Eigen::Vector3d(leader.pos_W_m + v.offset_m);
      agents[i]->sense(t);
    }
    if (k % Runner::kControlDivider == 0) {
      for (std::size_t j = 0; j < n; ++j) {
        const guidance::VehicleSample seen = agents[j]->seen();
        members[j] = {seen.pos_W_m, seen.vel_W_mps, spec.vehicles[j].offset_m, spec.vehicles[j].vehicle.body_radius_m, false};
      }
      for (std::size_t i = 0; i < n; ++i) {
        std::size_t c = 0;
        for (std::size_t j = 0; j < n; ++j) {
          if (j == i) continue;
          others[c] = members[j];
          others[c].neighbour = stopped[i] == 0 && stopped[j] == 0 && spec.edge(i, j);
          ++c;
        }
        guidance::TrajectorySample own = leader;
        guidance::Fleet fleet{spec.vehicles[i].offset_m, std::span<const guidance::FleetMember>(others.data(), c)};
        if (stopped[i] != 0) {  // holds where it stopped (its reference frozen), out of the formation
          own = guidance::TrajectorySample{};
          own.pos_W_m = hold[i];
          fleet.offset_m.setZero();
        }
        agents[i]->control(own, obs, &fleet, dt_ctrl);
      }
    }
    // Metrics: each vehicle's own, then the fleet's.
    for (std::size_t i = 0; i < n; ++i) in_zone[i] = static_cast<char>(agents[i]->measure(t, ideal[i], obs));
    bool any_zone = false;
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Vector3d& pi = agents[i]->state().pos_W_m;
      const double ri = spec.vehicles[i].vehicle.body_radius_m;
      for (std::size_t j = i + 1; j < n; ++j) {
        const double rj = spec.vehicles[j].vehicle.body_radius_m;
        const double d = (pi - agents[j]->state().pos_W_m).norm();
        fs.min_inter_vehicle_distance_m = std::min(fs.min_inter_vehicle_distance_m, d);
        fs.min_inter_vehicle_margin_m = std::min(fs.min_inter_vehicle_margin_m, d - (ri + rj));
        if (d < ri + rj) fs.collision = true;
      }
      if (stopped[i] != 0) continue;
      any_zone = any_zone || in_zone[i] != 0;
      for (std::size_t j = 0; j < n && !any_zone; ++j) {  // another vehicle's zone (vehicle_obstacle's)
        const double zone = spec.vehicles[j].vehicle.body_radius_m + lc.vehicle_margin_m + lc.vehicle_zone_m;
        any_zone = j != i && (ideal[i] - agents[j]->state().pos_W_m).norm() < zone;
      }
    }
    if (t >= Runner::kWarmup_s && !any_zone) {
      Eigen::Vector3d centre = Eigen::Vector3d::Zero();
      std::size_t moving = 0;
      for (std::size_t i = 0; i < n; ++i) {
        if (stopped[i] != 0) continue;
        centre += agents[i]->state().pos_W_m - spec.vehicles[i].offset_m;
        ++moving;
      }
      if (moving > 1) {
        centre /= static_cast<double>(moving);
        double worst_sq = 0.0;
        for (std::size_t i = 0; i < n; ++i) {
          if (stopped[i] != 0) continue;
          const double e_sq = (agents[i]->state().pos_W_m - spec.vehicles[i].offset_m - centre).squaredNorm();
          worst_sq = std::max(worst_sq, e_sq);
          all_sq_err += e_sq;
          ++all_err_count;
          if (fs.formation_acquired_s >= 0.0) {
            sq_err += e_sq;
            ++err_count;
          }
        }
        if (fs.formation_acquired_s < 0.0 && worst_sq <= kFormationAcquired_m * kFormationAcquired_m) {
          fs.formation_acquired_s = t;
        }
      }
    }
    if (k % Runner::kLogDivider == 0) {
      for (std::size_t i = 0; i < n && i < csvs.size(); ++i) {
        if (csvs[i] != nullptr) agents[i]->log_row(*csvs[i], t, ideal[i], obs);
      }
    }
    if (k == steps) break;
    for (std::size_t i = 0; i < n; ++i) agents[i]->physics(t, dt);
  }
  for (std::size_t i = 0; i < n; ++i) {
    fs.names.push_back(spec.vehicles[i].name);
    fs.vehicles.push_back(agents[i]->finish(ideal[i], steps));
    fs.collision = fs.collision || fs.vehicles.back().collision;
  }
  if (n < 2) fs.min_inter_vehicle_distance_m = fs.min_inter_vehicle_margin_m = -1.0;
  if (fs.formation_acquired_s < 0.0) {  // never in formation: the error over the whole run, not a silent 0
    sq_err = all_sq_err;
    err_count = all_err_count;
  }
  fs.formation_rms_error_m = err_count > 0 ? std::sqrt(sq_err / static_cast<double>(err_count)) : 0.0;
  const double cpu_s = thread_cpu_s() - cpu_start_s;
  fs.realtime_factor = cpu_s > 0.0 ? sc_.duration_s / cpu_s : 0.0;
  return fs;
}

namespace {

json::Json summary_json(const Summary& s) {
  using json::number;
  json::Json j = {{"name", s.name},
                  {"duration_s", number(s.duration_s)},
                  {"body_radius_m", number(s.body_radius_m)},
                  {"min_clearance_m", number(s.min_clearance_m)},
                  {"collision", s.collision},
                  {"max_deviation_m", number(s.max_deviation_m)},
                  {"rms_tracking_error_m", number(s.rms_tracking_error_m)},
                  {"final_error_m", number(s.final_error_m)},
                  {"zone_exit_time_s", number(s.zone_exit_time_s)},
                  {"recovery_time_s", number(s.recovery_time_s)},
                  {"recovered", s.recovered},
                  {"max_tilt_deg", number(s.max_tilt_deg)},
                  {"swing_m", number(s.swing_m)},
                  {"barrier_steps", s.barrier_steps},
                  {"overrun_steps", s.overrun_steps},
                  {"motor_saturation_fraction", number(s.motor_saturation_fraction)},
                  {"rejected_steps", s.rejected_steps},
                  {"finite", s.finite}};
  json::Json obstacles = json::Json::array();
  for (const auto& o : s.obstacles) {
    json::Json one = {{"min_clearance_m", number(o.min_clearance_m)}, {"time_of_min_s", number(o.time_of_min_s)}};
    obstacles.push_back(std::move(one));
  }
  j["obstacles"] = std::move(obstacles);
  return j;
}

}  // namespace

std::string to_json(const FleetSummary& s, bool include_timing) {
  using json::number;
  json::Json vehicles = json::Json::array();
  for (std::size_t i = 0; i < s.vehicles.size(); ++i) {
    json::Json v = summary_json(s.vehicles[i]);
    v["name"] = s.names[i];
    vehicles.push_back(std::move(v));
  }
  json::Json j = {{"name", s.name},
                  {"duration_s", number(s.duration_s)},
                  {"graph", s.graph},
                  {"min_inter_vehicle_distance_m", number(s.min_inter_vehicle_distance_m)},
                  {"min_inter_vehicle_margin_m", number(s.min_inter_vehicle_margin_m)},
                  {"formation_rms_error_m", number(s.formation_rms_error_m)},
                  {"formation_acquired_s", number(s.formation_acquired_s)},
                  {"collision", s.collision},
                  {"vehicles", std::move(vehicles)}};
  if (include_timing) j["realtime_factor"] = number(s.realtime_factor);
  return json::dump(j, 2);
}

std::string to_json(const Summary& s, bool include_timing) {
  json::Json j = summary_json(s);
  if (include_timing) j["realtime_factor"] = json::number(s.realtime_factor);
  return json::dump(j, 2);
}

std::string obstacles_csv(const Summary& s) {
  std::string out = "index,t_closest_s,x_m,y_m,z_m,radius_m,zone_radius_m,min_clearance_m\n";
  for (std::size_t m = 0; m < s.obstacles.size(); ++m) {
    const auto& o = s.obstacles[m];
    std::string line = std::to_string(m);
    put(line, o.time_of_min_s);
    put3(line, o.pos_at_min_W_m);
    put(line, o.radius_m);
    put(line, o.zone_radius_m);
    put(line, o.min_clearance_m);
    out += line + "\n";
  }
  return out;
}

}  // namespace lfc::scenario
