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
#include <numbers>
#include <ostream>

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

}  // namespace

Runner::Runner(const Scenario& scenario) : sc_(scenario) {}

Summary Runner::run(std::ostream* csv) {
  const double cpu_start_s = thread_cpu_s();
  const double dt = 1.0 / kPhysicsRate_hz;
  const double dt_ctrl = dt * kControlDivider;

  model::Quadrotor plant(sc_.vehicle);
  plant.reset_hover(sc_.initial_pos_W_m);
  model::Mixer mixer(sc_.vehicle);
  control::PositionController position(sc_.gains.position, sc_.vehicle);
  control::AttitudeController attitude(sc_.gains.attitude, sc_.vehicle);
  guidance::LfcGenerator lfc(sc_.gains.lfc, sc_.vehicle.body_radius_m);
  lfc.reset(sc_.initial_pos_W_m);

  const std::size_t n_obs = sc_.obstacles.size();
  std::vector<guidance::ObstacleState> obs(n_obs);
  Summary sum;
  sum.name = sc_.name;
  sum.duration_s = sc_.duration_s;
  sum.body_radius_m = sc_.vehicle.body_radius_m;
  sum.min_clearance_m = std::numeric_limits<double>::infinity();
  sum.obstacles.resize(n_obs);
  for (std::size_t m = 0; m < n_obs; ++m) {
    const auto o = sc_.obstacles[m].sample(0.0);
    sum.obstacles[m].min_clearance_m = std::numeric_limits<double>::infinity();
    sum.obstacles[m].radius_m = o.radius_m;
    sum.obstacles[m].zone_radius_m = o.zone_radius_m;
  }

  if (csv != nullptr) {
    std::string h = "t_s,ideal_x_m,ideal_y_m,ideal_z_m,ref_x_m,ref_y_m,ref_z_m,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,"
                    "roll_rad,pitch_rad,yaw_rad,vob_x_mps,vob_y_mps,vob_z_mps";
    for (std::size_t m = 0; m < n_obs; ++m) {
      const std::string k = "obs" + std::to_string(m);
      h += "," + k + "_x_m," + k + "_y_m," + k + "_z_m";
    }
    h += ",motor0,motor1,motor2,motor3\n";
    *csv << h;
  }

  const long steps = std::lround(sc_.duration_s * kPhysicsRate_hz);
  double sq_err = 0.0;
  long rms_count = 0;
  long sat_count = 0;
  double last_big_error_s = -1.0;
  double min_cos_tilt = 1.0;
  // Per obstacle over the swing window: whether its zone held the leader or the vehicle
  // throughout, and the range of the vehicle's clearance to it.
  std::vector<char> swing_leader_in(n_obs, 1);
  std::vector<char> swing_vehicle_in(n_obs, 1);
  std::vector<double> swing_lo(n_obs, std::numeric_limits<double>::infinity());
  std::vector<double> swing_hi(n_obs, -std::numeric_limits<double>::infinity());
  const double swing_from_s = sc_.duration_s - kSwingWindow_s;
  model::MixerOutput mix;
  guidance::TrajectorySample leader = sc_.reference.sample(0.0);
  SensedMocap sensed(sc_.sensing, sc_.initial_pos_W_m);
  std::string line;
  line.reserve(512);

  for (long k = 0; k <= steps; ++k) {
    const double t = static_cast<double>(k) * dt;
    const model::QuadState& x = plant.state();
    leader = sc_.reference.sample(t);
    for (std::size_t m = 0; m < n_obs; ++m) obs[m] = sc_.obstacles[m].sample(t);

    if (sc_.sensing.enabled) sensed.advance(t, x);
    if (k % kControlDivider == 0) {
      const guidance::VehicleSample vs =
          sc_.sensing.enabled ? sensed.vehicle() : guidance::VehicleSample{x.pos_W_m, x.vel_W_mps};
      if (lfc.step(leader, vs, obs, dt_ctrl) != Status::ok) ++sum.rejected_steps;
      if (lfc.state().barrier_active > 0) ++sum.barrier_steps;
      if (lfc.state().overrun_obstacles > 0) ++sum.overrun_steps;
      const guidance::LfcOutput& r = lfc.output();
      const control::PositionSetpoint sp{r.pos_W_m, r.vel_W_mps, r.acc_W_mps2, 0.0};
      if (position.update(sp, vs.pos_W_m, vs.vel_W_mps, dt_ctrl) != Status::ok) ++sum.rejected_steps;
    }

    // Metrics at every plant step.
    const double err = (x.pos_W_m - leader.pos_W_m).norm();
    bool in_zone = false;
    for (std::size_t m = 0; m < n_obs; ++m) {
      const double c = obs[m].clearance_m(x.pos_W_m);
      if (c < sum.obstacles[m].min_clearance_m) {
        sum.obstacles[m].min_clearance_m = c;
        sum.obstacles[m].time_of_min_s = t;
        sum.obstacles[m].pos_at_min_W_m = obs[m].pos_W_m;
      }
      sum.min_clearance_m = std::min(sum.min_clearance_m, c);
      in_zone = in_zone || obs[m].zone_contains(leader.pos_W_m);
      if (t >= swing_from_s) {
        swing_leader_in[m] = static_cast<char>(swing_leader_in[m] != 0 && obs[m].zone_contains(leader.pos_W_m));
        swing_vehicle_in[m] = static_cast<char>(swing_vehicle_in[m] != 0 && obs[m].zone_contains(x.pos_W_m));
        swing_lo[m] = std::min(swing_lo[m], c);
        swing_hi[m] = std::max(swing_hi[m], c);
      }
    }
    if (in_zone) sum.zone_exit_time_s = t;
    if (err > kBackWithin_m) last_big_error_s = t;
    sum.max_deviation_m = std::max(sum.max_deviation_m, err);
    if (!in_zone && t >= kWarmup_s) {
      sq_err += err * err;
      ++rms_count;
    }
    // z component of z_B in W: 1 - 2 (qx^2 + qy^2)
    min_cos_tilt = std::min(min_cos_tilt, 1.0 - 2.0 * (x.q_WB.x() * x.q_WB.x() + x.q_WB.y() * x.q_WB.y()));
    sum.finite = sum.finite && finite(x.pos_W_m) && finite(x.vel_W_mps) && finite(x.q_WB.coeffs());

    if (csv != nullptr && k % kLogDivider == 0) {
      const EulerZyx e = euler_zyx(x.q_WB);
      const double roll = e.roll_rad, pitch = e.pitch_rad, yaw = e.yaw_rad;
      line.clear();
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.3f", t);
      line += buf;
      put3(line, leader.pos_W_m);
      put3(line, lfc.output().pos_W_m);
      put3(line, x.pos_W_m);
      put3(line, x.vel_W_mps);
      put(line, roll);
      put(line, pitch);
      put(line, yaw);
      put3(line, lfc.state().v_ob_W_mps);
      for (std::size_t m = 0; m < n_obs; ++m) put3(line, obs[m].pos_W_m);
      for (double c : mix.command) put(line, c);
      line += '\n';
      *csv << line;
    }
    if (k == steps) break;

    const control::PositionOutput& po = position.output();
    if (attitude.update(x.q_WB, x.omega_B_radps, po.q_WB_desired, dt) != Status::ok) ++sum.rejected_steps;
    if (mixer.mix(po.thrust_N, attitude.torque_B_Nm(), mix) != Status::ok) ++sum.rejected_steps;
    if (mix.saturated) ++sat_count;
    for (double c : mix.command) sum.finite = sum.finite && finite(c);
    plant.set_disturbance(sc_.disturbance.at(t));
    if (plant.step(mix.command, dt) != Status::ok) ++sum.rejected_steps;
  }

  for (std::size_t m = 0; m < n_obs; ++m) {
    const bool held = swing_leader_in[m] != 0 || swing_vehicle_in[m] != 0;
    if (held && swing_hi[m] >= swing_lo[m]) sum.swing_m = std::max(sum.swing_m, swing_hi[m] - swing_lo[m]);
  }
  sum.max_tilt_deg = std::acos(std::clamp(min_cos_tilt, -1.0, 1.0)) * 180.0 / std::numbers::pi;
  sum.final_error_m = (plant.state().pos_W_m - leader.pos_W_m).norm();
  sum.rms_tracking_error_m = rms_count > 0 ? std::sqrt(sq_err / static_cast<double>(rms_count)) : 0.0;
  sum.collision = sum.min_clearance_m < sc_.vehicle.body_radius_m;
  sum.recovered = sum.final_error_m <= kBackWithin_m;
  if (sum.zone_exit_time_s >= 0.0) sum.recovery_time_s = std::max(0.0, last_big_error_s - sum.zone_exit_time_s);
  sum.motor_saturation_fraction = static_cast<double>(sat_count) / static_cast<double>(std::max(steps, 1L));
  const double cpu_s = thread_cpu_s() - cpu_start_s;
  sum.realtime_factor = cpu_s > 0.0 ? sc_.duration_s / cpu_s : 0.0;
  return sum;
}

std::string to_json(const Summary& s, bool include_timing) {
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
  if (include_timing) j["realtime_factor"] = number(s.realtime_factor);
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
