#include "telemetry.hpp"

#include "lfc/common/attitude.hpp"
#include "lfc/common/clock.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace lfc::lfcd {

namespace {

dds::FlightModeKind mode_of(flight::State s, flight::Failsafe f) {
  switch (s) {
    case flight::State::kDisarmed: return dds::FlightModeKind::Disarmed;
    case flight::State::kArmed: return dds::FlightModeKind::Armed;
    case flight::State::kTakeoff: return dds::FlightModeKind::Takeoff;
    case flight::State::kHold: return f == flight::Failsafe::kNone ? dds::FlightModeKind::Hover : dds::FlightModeKind::Failsafe;
    case flight::State::kMission: return dds::FlightModeKind::Trajectory;
    case flight::State::kLand: return f == flight::Failsafe::kNone ? dds::FlightModeKind::Landing : dds::FlightModeKind::Failsafe;
    case flight::State::kKilled: return dds::FlightModeKind::Killed;
  }
  return dds::FlightModeKind::Failsafe;
}

}  // namespace

Telemetry::Telemetry(dds::Participant& participant, const DaemonConfig& config, Sources sources)
    : cfg_(config), src_(std::move(sources)), pub_(participant, config.dds) {
  if (!cfg_.telemetry.trajectory_file.empty()) {
    csv_.open(cfg_.telemetry.trajectory_file);
    if (!csv_) throw std::runtime_error("telemetry.trajectory_file: cannot write '" + cfg_.telemetry.trajectory_file + "'");
    csv_ << "t_s,ideal_x_m,ideal_y_m,ideal_z_m,ref_x_m,ref_y_m,ref_z_m,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,"
            "roll_rad,pitch_rad,yaw_rad,vob_x_mps,vob_y_mps,vob_z_mps,obs0_x_m,obs0_y_m,obs0_z_m,"
            "motor0,motor1,motor2,motor3\n";
  }
}

void Telemetry::write_row(std::int64_t now_ns, const ReferenceState& r, const AttitudeCommand& c) {
  if (!csv_.is_open() || r.state == flight::State::kDisarmed || r.state == flight::State::kKilled) return;
  if (csv_t0_ns_ == 0) csv_t0_ns_ = now_ns;
  const EulerZyx e = euler_zyx(eigq(r.mocap.q_WB));
  const double roll = e.roll_rad, pitch = e.pitch_rad, yaw = e.yaw_rad;
  ObstacleSet ob;
  Arr3 o{0.0, 0.0, 0.0};
  if (src_.obstacles.read(ob) > 0 && ob.count > 0) o = ob.items[0].pos_W_m;
  char line[640];
  std::snprintf(line, sizeof line,
                "%.3f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,"
                "%.4f,%.4f,%.4f,%.3f,%.3f,%.3f,%.3f\n",
                static_cast<double>(now_ns - csv_t0_ns_) * 1e-9, r.ideal_pos_W_m[0], r.ideal_pos_W_m[1],
                r.ideal_pos_W_m[2], r.pos_W_m[0], r.pos_W_m[1], r.pos_W_m[2], r.mocap.pos_W_m[0], r.mocap.pos_W_m[1],
                r.mocap.pos_W_m[2], r.mocap.vel_W_mps[0], r.mocap.vel_W_mps[1], r.mocap.vel_W_mps[2], roll, pitch, yaw,
                r.obstacle_vel_W_mps[0], r.obstacle_vel_W_mps[1], r.obstacle_vel_W_mps[2], o[0], o[1], o[2],
                c.thrust_fraction, c.thrust_fraction, c.thrust_fraction, c.thrust_fraction);
  csv_ << line;
}

Telemetry::~Telemetry() { stop(); }

void Telemetry::start() { thread_ = std::thread([this] { loop(); }); }

void Telemetry::stop() {
  stop_.store(true);
  if (thread_.joinable()) thread_.join();
}

void Telemetry::publish_mode(const ReferenceState& r, flight::Reason reason) {
  dds::FlightModeOut m;
  m.stamp_ns = mono_now_ns();
  m.mode = mode_of(r.state, r.failsafe);
  m.reason.assign(flight::to_string(reason));
  pub_.publish(m);
}

void Telemetry::flush() {
  ReferenceState r;
  (void)src_.reference.read(r);
  while (flight::Transition* t = src_.transitions.front()) {
    if (t->from == t->to) {
      spdlog::warn("{}: {}", flight::to_string(t->to), flight::to_string(t->reason));
    } else if (flight::is_failsafe(t->reason)) {
      spdlog::warn("transition {} -> {}: {}", flight::to_string(t->from), flight::to_string(t->to),
                   flight::to_string(t->reason));
    } else {
      spdlog::info("transition {} -> {}: {}", flight::to_string(t->from), flight::to_string(t->to),
                   flight::to_string(t->reason));
    }
    ReferenceState shown = r;
    shown.state = t->to;
    publish_mode(shown, t->reason);
    last_state_.store(t->to);
    src_.transitions.pop();
  }
}

void Telemetry::publish_health(std::int64_t now_ns) {
  dds::HealthOut h;
  h.stamp_ns = now_ns;
  for (const rt::ThreadMonitor* m : src_.monitors) {
    if (h.thread_count >= h.threads.size()) break;
    const rt::ThreadStats s = m->snapshot();
    dds::ThreadStatsOut& t = h.threads[h.thread_count++];
    t.name.assign(m->config().name);
    t.period_s = static_cast<double>(m->config().period_ns) * 1e-9;
    t.cycles = s.cycles;
    t.deadline_misses = s.missed_deadlines;
    t.wakeup_latency_mean_us = static_cast<double>(s.wake_latency.mean_ns) * 1e-3;
    t.wakeup_latency_max_us = static_cast<double>(s.wake_latency.max_ns) * 1e-3;
    t.exec_time_max_us = static_cast<double>(s.exec_time.max_ns) * 1e-3;
    t.faults = s.faults;
    h.faults |= s.faults;
  }
  BusHealth b;
  if (src_.bus.read(b) > 0) {
    for (std::size_t i = 0; i < b.esc_count && i < h.escs.size(); ++i) h.escs[h.esc_count++] = b.escs[i];
    dds::CanNodeOut& fc = h.can_nodes[h.can_node_count++];
    fc.node_id = cfg_.can.fc_node_id;
    fc.health = b.fc_health;
    fc.online = b.fc_node_online;
    fc.age_s = static_cast<double>(b.ahrs_age_ns) * 1e-9;
  }
  const auto& c = src_.mocap_reader.processor().counters();
  h.mocap.received = c.received.load();
  h.mocap.accepted = c.accepted.load();
  h.mocap.rejected_nan = c.rejected_nan.load();
  h.mocap.rejected_stale = c.rejected_stale.load();
  h.mocap.rejected_out_of_order = c.rejected_out_of_order.load();
  h.mocap.rejected_jump = c.rejected_jump.load();
  h.mocap.rejected_future = c.rejected_future.load();
  MocapState m;
  if (src_.mocap.read(m) > 0) {
    h.mocap.rate_hz = m.rate_hz;
    h.mocap.age_ms = static_cast<double>(now_ns - m.receive_ns) * 1e-6;
  }
  if (h.faults != 0) h.fault_text.assign(rt::fault_names(h.faults));
  pub_.publish(h);
}

void Telemetry::loop() {
  const auto period = std::chrono::nanoseconds(static_cast<std::int64_t>(1e9 / cfg_.telemetry.rate_hz));
  std::int64_t next_health = 0, next_mode = 0, next_overrun_log = 0;
  while (!stop_.load()) {
    const std::int64_t now = mono_now_ns();
    flush();
    MocapState m;
    if (src_.mocap.read(m) > 0) {
      dds::StateOut s;
      s.stamp_ns = m.valid_at_ns;
      s.pos_W_m = m.pos_W_m;
      s.vel_W_mps = m.vel_W_mps;
      s.q_WB = m.q_WB;
      pub_.publish(s);
    }
    ReferenceState r;
    if (src_.reference.read(r) > 0) {
      dds::ReferenceOut o;
      o.stamp_ns = r.stamp_ns;
      o.pos_W_m = r.pos_W_m;
      o.vel_W_mps = r.vel_W_mps;
      o.acc_W_mps2 = r.acc_W_mps2;
      o.yaw_rad = r.yaw_rad;
      o.ideal_pos_W_m = r.ideal_pos_W_m;
      o.ideal_vel_W_mps = r.ideal_vel_W_mps;
      o.obstacle_vel_W_mps = r.obstacle_vel_W_mps;
      o.obstacles_in_zone = r.obstacles_in_zone;
      pub_.publish(o);
      if (r.overrun_events != overrun_events_logged_ && now >= next_overrun_log) {  // at most 1/s
        spdlog::warn("guidance: {} obstacle(s) closing faster than the reference may move away "
                     "(lfc.max_ref_speed_mps): the keep-out cannot be held ({} such event(s) so far)",
                     r.obstacles_overrun, r.overrun_events);
        overrun_events_logged_ = r.overrun_events;
        next_overrun_log = now + 1'000'000'000;
      }
      if (now >= next_mode) {
        next_mode = now + 1'000'000'000;
        publish_mode(r, r.last_reason);
      }
    }
    AttitudeCommand c;
    if (src_.command.read(c) > 0) {
      write_row(now, r, c);
      dds::SetpointOut sp;
      sp.stamp_ns = c.stamp_ns;
      sp.thrust_N = c.thrust_N;
      sp.q_WB_des = c.q_WB_des;
      sp.force_W_N = c.force_W_N;
      sp.saturated = c.saturated;
      pub_.publish(sp);
    }
    if (now >= next_health) {
      next_health = now + 500'000'000;
      publish_health(now);
    }
    std::this_thread::sleep_for(period);
  }
}

}  // namespace lfc::lfcd
