#include "lfc/scenario/runner.hpp"

#include "lfc/common/attitude.hpp"
#include "lfc/common/json.hpp"
#include "lfc/model/mixer.hpp"

#include <algorithm>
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
  guidance::LfcGenerator lfc(sc_.gains.lfc);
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
  model::MixerOutput mix;
  guidance::TrajectorySample leader = sc_.reference.sample(0.0);
  std::string line;
  line.reserve(512);

  for (long k = 0; k <= steps; ++k) {
    const double t = static_cast<double>(k) * dt;
    const model::QuadState& x = plant.state();
    leader = sc_.reference.sample(t);
    for (std::size_t m = 0; m < n_obs; ++m) obs[m] = sc_.obstacles[m].sample(t);

    if (k % kControlDivider == 0) {
      const guidance::VehicleSample vs{x.pos_W_m, x.vel_W_mps};
      if (lfc.step(leader, vs, obs, dt_ctrl) != Status::ok) ++sum.rejected_steps;
      const guidance::LfcOutput& r = lfc.output();
      const control::PositionSetpoint sp{r.pos_W_m, r.vel_W_mps, r.acc_W_mps2, 0.0};
      if (position.update(sp, x.pos_W_m, x.vel_W_mps, dt_ctrl) != Status::ok) ++sum.rejected_steps;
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
