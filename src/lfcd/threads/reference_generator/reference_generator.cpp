#include "reference_generator.hpp"

#include "lfc/common/clock.hpp"
#include "lfc/lfcd/bus_freshness.hpp"

#include <algorithm>
#include <cmath>

namespace lfc::lfcd {

namespace {

bool to_flight_command(dds::CommandKind k, flight::Command& out) noexcept {
  switch (k) {
    case dds::CommandKind::Arm: out = flight::Command::kArm; return true;
    case dds::CommandKind::Disarm: out = flight::Command::kDisarm; return true;
    case dds::CommandKind::Takeoff: out = flight::Command::kTakeoff; return true;
    case dds::CommandKind::Land: out = flight::Command::kLand; return true;
    case dds::CommandKind::StartTrajectory: out = flight::Command::kMission; return true;
    case dds::CommandKind::StopTrajectory: out = flight::Command::kHold; return true;
    case dds::CommandKind::Kill: out = flight::Command::kKill; return true;
    default: return false;
  }
}

}  // namespace

ReferenceGenerator::ReferenceGenerator(const DaemonConfig& config, Buffers buffers)
    : cfg_(config), buf_(buffers), sm_(config.flight), lfc_(config.gains.lfc) {}

flight::Inputs ReferenceGenerator::inputs(std::int64_t now_ns, const MocapState& m, const BusHealth& b) const noexcept {
  flight::Inputs in;
  in.now_ns = now_ns;
  in.mocap_received = m.seq > 0;
  in.mocap_age_ns = m.seq > 0 ? now_ns - m.receive_ns : 0;
  in.mocap_rate_hz = m.rate_hz;
  in.pos_W_m = eig(m.pos_W_m);
  in.vel_W_mps = m.vel_valid ? eig(m.vel_W_mps) : Eigen::Vector3d::Zero();
  const BusView bus = judge_bus(b, now_ns, cfg_.can.ahrs_timeout_ms);
  in.attitude_online = bus.attitude_online;
  in.fc_node_online = bus.fc_node_online;
  in.ahrs_age_ns = b.ahrs_stamp_ns > 0 ? std::max<std::int64_t>(0, now_ns - b.ahrs_stamp_ns) : -1;
  in.escs_online = bus.escs_online;
  in.escs_healthy = bus.escs_healthy;
  SupervisorState sup;
  if (buf_.supervisor.read(sup) > 0) in.deadline_misses = sup.deadline_misses;
  in.mission_loaded = true;
  in.mission_complete = mission_complete_;
  return in;
}

void ReferenceGenerator::apply_commands(const flight::Inputs& in) noexcept {
  while (dds::CommandRequest* req = buf_.commands.front()) {
    CommandAnswer a;
    a.request_id = req->request_id;
    a.raw_kind = req->raw_kind;
    flight::Command c{};
    if (!to_flight_command(req->kind, c)) {
      a.reason = flight::to_string(flight::Reason::kRejectUnknownCommand);
    } else {
      const flight::CommandResult r = sm_.command(c, in);
      a.accepted = r.accepted;
      a.reason = flight::to_string(r.reason);
    }
    buf_.commands.pop();
    buf_.answers.try_push(a);  // a full answer queue drops (and counts) the ack, never blocks
  }
}

void ReferenceGenerator::cycle(rt::CycleContext& ctx) noexcept {
  const std::int64_t now = mono_now_ns();
  MocapState m;
  const bool have_mocap = buf_.mocap.read(m) > 0;
  BusHealth b;
  (void)buf_.bus.read(b);
  const flight::Inputs in = inputs(now, have_mocap ? m : MocapState{}, b);
  apply_commands(in);
  const flight::Output& o = sm_.step(in);
  while (seen_transitions_ != o.transitions) {
    // Only the newest transition is kept in Output; intermediate ones within one cycle are
    // rare (a command and a failsafe together) and the last one carries the final reason.
    seen_transitions_ = o.transitions;
    buf_.transitions.try_push(o.last);
  }
  const double dt_s = last_cycle_ns_ > 0 ? std::clamp(static_cast<double>(now - last_cycle_ns_) * 1e-9, 1e-4, 0.1) : 0.01;
  last_cycle_ns_ = now;
  build_reference(o, m, now, dt_s);
  ref_.mocap_fresh = in.mocap_received && static_cast<double>(in.mocap_age_ns) <= cfg_.flight.mocap_stale_ms * 1e6;
  ref_.generated_ns = mono_now_ns();
  buf_.out.write(ref_);  // wakes the position loop
  if (have_mocap) ctx.input_stamp_ns = m.receive_ns;
}

void ReferenceGenerator::build_reference(const flight::Output& o, const MocapState& m, std::int64_t now_ns,
                                         double dt_s) noexcept {
  const bool entered = ref_.transitions != o.transitions;
  const Eigen::Vector3d p = eig(m.pos_W_m);
  const Eigen::Vector3d v = m.vel_valid ? eig(m.vel_W_mps) : Eigen::Vector3d::Zero();
  Eigen::Vector3d r = eig(ref_.pos_W_m);
  Eigen::Vector3d rv = Eigen::Vector3d::Zero();
  Eigen::Vector3d ra = Eigen::Vector3d::Zero();
  Eigen::Vector3d ideal = r;
  Eigen::Vector3d ideal_v = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_ob = Eigen::Vector3d::Zero();
  std::uint32_t in_zone = 0;
  const bool was_mission = ref_.target == flight::Target::kMission && ref_.action == flight::Action::kTrack;

  if (o.action != flight::Action::kTrack) {
    r = p;  // nothing to track: the reference rests on the vehicle, ready for the next state
    ideal = p;
  } else {
    if (entered && ref_.action != flight::Action::kTrack) r = p;  // tracking starts from here
    switch (o.target) {
      case flight::Target::kTakeoff: {
        const double step = cfg_.reference.takeoff_speed_mps * dt_s;
        r.x() = o.point_W_m.x();
        r.y() = o.point_W_m.y();
        if (r.z() < o.point_W_m.z() - step) {
          r.z() += step;
          rv.z() = cfg_.reference.takeoff_speed_mps;
        } else {
          r.z() = o.point_W_m.z();
        }
        ideal = r;
        break;
      }
      case flight::Target::kHold:
        r = o.point_W_m;
        ideal = r;
        break;
      case flight::Target::kMission: {
        if (entered || !was_mission) {
          mission_start_ns_ = now_ns;
          mission_complete_ = false;
          lfc_.reset(r);
          metrics_ = MissionMetrics{};
          err_sq_sum_ = 0.0;
          err_count_ = 0;
        }
        const double t_s = static_cast<double>(now_ns - mission_start_ns_) * 1e-9;
        const guidance::TrajectorySample leader = cfg_.mission.sample(std::min(t_s, cfg_.mission_duration_s));
        ObstacleBuffer ob;
        std::size_t n = 0;
        if (buf_.obstacles.read(ob) > 0) {
          for (std::size_t i = 0; i < ob.count && i < kMaxObstacles; ++i) {
            guidance::ObstacleState& s = obstacles_[n];
            s.pos_W_m = eig(ob.items[i].pos_W_m);
            s.vel_W_mps = eig(ob.items[i].vel_W_mps);
            s.radius_m = ob.items[i].radius_m;
            s.zone_radius_m = ob.items[i].zone_radius_m;
            s.shape = ob.items[i].half_height_m > 0.0 ? guidance::Shape::cylinder : guidance::Shape::sphere;
            s.half_height_m = ob.items[i].half_height_m > 0.0 ? ob.items[i].half_height_m : 0.0;
            if (s.valid()) ++n;
          }
        }
        const guidance::VehicleSample vehicle{p, v};
        lfc_.step(leader, vehicle, std::span<const guidance::ObstacleState>(obstacles_.data(), n), dt_s);
        r = lfc_.output().pos_W_m;
        rv = lfc_.output().vel_W_mps;
        ra = lfc_.output().acc_W_mps2;
        ideal = leader.pos_W_m;
        ideal_v = leader.vel_W_mps;
        v_ob = lfc_.state().v_ob_W_mps;
        in_zone = static_cast<std::uint32_t>(lfc_.state().active_obstacles);
        leader_pos_W_m_ = leader.pos_W_m;
        const bool ended = t_s >= cfg_.mission_duration_s;
        track_mission(p, n, ended);
        mission_complete_ = ended;
        break;
      }
      case flight::Target::kLand: {
        r.x() = o.point_W_m.x();
        r.y() = o.point_W_m.y();
        // Keep going below the floor: the landed check (low and still) ends the state.
        const double floor = o.ground_z_m - 0.3;
        if (r.z() > floor) {
          r.z() -= cfg_.flight.land_speed_mps * dt_s;
          rv.z() = -cfg_.flight.land_speed_mps;
        }
        ideal = r;
        break;
      }
      case flight::Target::kNone:
        r = p;
        ideal = p;
        break;
    }
  }
  ref_.state = o.state;
  ref_.action = o.action;
  ref_.target = o.target;
  ref_.failsafe = o.failsafe;
  ref_.last_reason = o.last.reason;
  ref_.transitions = o.transitions;
  ref_.ahrs_late_events = o.ahrs_late_events;
  ref_.deadline_bursts = o.deadline_bursts;
  ref_.pos_W_m = arr(r);
  ref_.vel_W_mps = arr(rv);
  ref_.acc_W_mps2 = arr(ra);
  ref_.yaw_rad = cfg_.reference.yaw_rad;
  ref_.ideal_pos_W_m = arr(ideal);
  ref_.ideal_vel_W_mps = arr(ideal_v);
  ref_.obstacle_vel_W_mps = arr(v_ob);
  ref_.obstacles_in_zone = in_zone;
  ref_.mocap_pos_W_m = m.pos_W_m;
  ref_.mocap_vel_W_mps = m.vel_valid ? m.vel_W_mps : Arr3{};
  ref_.mocap_q_WB = m.q_WB;
  ref_.mocap_receive_ns = m.receive_ns;
  ref_.mocap_valid_at_ns = m.valid_at_ns;
  ref_.mocap_sent_realtime_ns = m.sent_realtime_ns;
  ref_.stamp_ns = now_ns;
}

void ReferenceGenerator::track_mission(const Eigen::Vector3d& p_W_m, std::size_t n_obstacles, bool mission_ended) noexcept {
  if (metrics_.samples > 0 && mission_complete_) return;  // frozen at the end
  const double err = (p_W_m - leader_pos_W_m_).norm();
  bool leader_in_zone = false;
  for (std::size_t i = 0; i < n_obstacles; ++i) {
    metrics_.min_clearance_m = std::min(metrics_.min_clearance_m, obstacles_[i].clearance_m(p_W_m));
    leader_in_zone = leader_in_zone || obstacles_[i].zone_contains(leader_pos_W_m_);
  }
  metrics_.flown = true;
  metrics_.max_deviation_m = std::max(metrics_.max_deviation_m, err);
  if (!leader_in_zone) {
    err_sq_sum_ += err * err;
    ++err_count_;
  }
  metrics_.rms_tracking_error_m = err_count_ > 0 ? std::sqrt(err_sq_sum_ / static_cast<double>(err_count_)) : 0.0;
  metrics_.final_error_m = err;
  metrics_.samples++;
  metrics_.duration_s = std::min(static_cast<double>(last_cycle_ns_ - mission_start_ns_) * 1e-9, cfg_.mission_duration_s);
  if (mission_ended) metrics_.duration_s = cfg_.mission_duration_s;
  buf_.metrics.write(metrics_);
}

}  // namespace lfc::lfcd
