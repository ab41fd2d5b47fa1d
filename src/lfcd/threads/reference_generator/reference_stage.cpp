#include "reference_stage.hpp"

#include "lfc/lfcd/bus_freshness.hpp"

#include <algorithm>
#include <cmath>

namespace lfc::lfcd {

namespace {

bool to_flight_command(command::CommandKind k, flight::Command& out) noexcept {
  switch (k) {
    case command::CommandKind::Arm: out = flight::Command::kArm; return true;
    case command::CommandKind::Disarm: out = flight::Command::kDisarm; return true;
    case command::CommandKind::Takeoff: out = flight::Command::kTakeoff; return true;
    case command::CommandKind::Land: out = flight::Command::kLand; return true;
    case command::CommandKind::StartTrajectory: out = flight::Command::kMission; return true;
    case command::CommandKind::StopTrajectory: out = flight::Command::kHold; return true;
    case command::CommandKind::Kill: out = flight::Command::kKill; return true;
    default: return false;
  }
}

}  // namespace

ReferenceStage::ReferenceStage(const StageConfig& config)
    : cfg_(config), sm_(config.flight), lfc_(config.gains.lfc, config.vehicle.body_radius_m) {}

namespace {
// The mocap reading of a step: nothing received yet reads as the empty sample (seq 0).
const MocapState& mocap_of(const ReferenceInputs& in) noexcept {
  static const MocapState kNone{};
  return in.mocap != nullptr ? *in.mocap : kNone;
}
// The fleet's odometry of a step: nothing received yet reads as no member heard.
const FleetView& fleet_of(const ReferenceInputs& in) noexcept {
  static const FleetView kNothingHeard{};
  return in.fleet != nullptr ? *in.fleet : kNothingHeard;
}
}  // namespace

flight::Inputs ReferenceStage::judge(const ReferenceInputs& in, std::int64_t now_ns) const noexcept {
  const MocapState& m = mocap_of(in);
  flight::Inputs f;
  f.now_ns = now_ns;
  f.mocap_received = m.seq > 0;
  // A sample written between the cycle's wake-up and its read is as fresh as can be.
  f.mocap_age_ns = m.seq > 0 ? std::max<std::int64_t>(0, now_ns - m.receive_ns) : 0;
  f.mocap_rate_hz = m.rate_hz;
  f.pos_W_m = eig(m.pos_W_m);
  f.vel_W_mps = m.vel_valid ? eig(m.vel_W_mps) : Eigen::Vector3d::Zero();
  const BusView bus = judge_bus(in.bus, now_ns, cfg_.can.ahrs_timeout_ms);
  f.attitude_online = bus.attitude_online;
  f.fc_node_online = bus.fc_node_online;
  f.ahrs_age_ns = bus.ahrs_age_ns;
  f.escs_online = bus.escs_online;
  f.escs_healthy = bus.escs_healthy;
  if (in.supervisor != nullptr) f.loop_misses = in.supervisor->loop_misses;
  f.mission_loaded = true;
  f.mission_complete = mission_complete_;
  return f;
}

void ReferenceStage::answer(std::span<const command::CommandRequest> commands, const flight::Inputs& in) noexcept {
  answer_count_ = 0;
  for (const command::CommandRequest& req : commands) {
    if (answer_count_ == answers_.size()) break;
    CommandAnswer& a = answers_[answer_count_++];
    a = CommandAnswer{};
    a.request_id = req.request_id;
    a.client_id = req.client_id;
    a.raw_kind = req.raw_kind;
    flight::Command c{};
    if (!to_flight_command(req.kind, c)) {
      a.reason = flight::to_string(flight::Reason::kRejectUnknownCommand);
    } else {
      const flight::CommandResult r = sm_.command(c, in);
      a.accepted = r.accepted;
      a.reason = flight::to_string(r.reason);
      // The leader's t = 0 of a fleet start (else: now, when MISSION is entered).
      if (r.accepted && c == flight::Command::kMission) {
        pending_start_ns_ = req.start_mono_ns;
        mission_pending_ = true;
      }
    }
  }
}

ReferenceOutputs ReferenceStage::step(const ReferenceInputs& in, std::int64_t now_ns) noexcept {
  const MocapState& m = mocap_of(in);
  const flight::Inputs f = judge(in, now_ns);
  answer(in.commands, f);
  const flight::Output& o = sm_.step(f);
  // Every transition of this step (a command and a failsafe, or two failsafes of one stall).
  const std::size_t n_new = o.transitions_since(seen_transitions_, new_transitions_);
  seen_transitions_ = o.transitions;
  const double dt_s =
      last_cycle_ns_ > 0 ? std::clamp(static_cast<double>(now_ns - last_cycle_ns_) * 1e-9, 1e-4, 0.1) : 0.01;
  last_cycle_ns_ = now_ns;
  metrics_updated_ = false;
  if (cfg_.fleet.enabled()) {
    fleet_judgement_ = judge_fleet(cfg_.fleet, fleet_of(in), now_ns, fleet_members_);
  }
  build_reference(o, m, in.obstacles, now_ns, dt_s);
  ref_.mocap_fresh = f.mocap_received && static_cast<double>(f.mocap_age_ns) <= cfg_.flight.mocap_stale_ms * 1e6;
  return ReferenceOutputs{ref_, std::span<const CommandAnswer>(answers_.data(), answer_count_),
                          std::span<const flight::Transition>(new_transitions_.data(), n_new),
                          metrics_updated_ ? &metrics_ : nullptr};
}

void ReferenceStage::build_reference(const flight::Output& o, const MocapState& m, const ObstacleSet* obstacles,
                                     std::int64_t now_ns, double dt_s) noexcept {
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
  std::uint32_t overrun = 0;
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
          // A fleet vehicle's leader is the fleet's: a re-entry after a failsafe (mocap stale
          // and back) goes on along the common time line; only a new start command restarts it.
          // A single vehicle restarts its mission at every entry, as it always did.
          if (!cfg_.fleet.enabled() || mission_pending_) {
            mission_start_ns_ = pending_start_ns_ != 0 ? pending_start_ns_ : now_ns;
            mission_complete_ = false;
            metrics_ = MissionMetrics{};
            err_sq_sum_ = 0.0;
            err_count_ = 0;
          }
          pending_start_ns_ = 0;
          mission_pending_ = false;
          lfc_.reset(r);
        }
        const double t_s = static_cast<double>(now_ns - mission_start_ns_) * 1e-9;
        // Before a fleet's common start the leader waits at L(0).
        const guidance::TrajectorySample leader = cfg_.mission.sample(std::clamp(t_s, 0.0, cfg_.mission_duration_s));
        std::size_t n = 0;
        if (obstacles != nullptr) {
          for (std::size_t i = 0; i < obstacles->count && i < kMaxObstacles; ++i) {
            obstacles_[n] = guidance::ObstacleState::from(obstacles->items[i]);
            if (obstacles_[n].valid()) ++n;
          }
        }
        const guidance::VehicleSample vehicle{p, v};
        const std::span<const guidance::ObstacleState> obstacle_span(obstacles_.data(), n);
        // A single vehicle is a fleet of one (no offset, no members): bit for bit the single
        // generator's step (Fleet.AFleetOfOneIsTheSingleGeneratorBitForBit).
        const Eigen::Vector3d slot_offset =
            cfg_.fleet.enabled() ? Eigen::Vector3d(eig(cfg_.fleet.offset_m)) : Eigen::Vector3d(Eigen::Vector3d::Zero());
        const guidance::Fleet fleet{slot_offset, std::span<const guidance::FleetMember>(fleet_members_.data(),
                                                                                         fleet_judgement_.members)};
        lfc_.step(leader, vehicle, obstacle_span, fleet, dt_s);
        r = lfc_.output().pos_W_m;
        rv = lfc_.output().vel_W_mps;
        ra = lfc_.output().acc_W_mps2;
        ideal = leader.pos_W_m + slot_offset;  // this vehicle's slot L + d_i
        ideal_v = leader.vel_W_mps;
        v_ob = lfc_.state().v_ob_W_mps;
        in_zone = static_cast<std::uint32_t>(lfc_.state().active_obstacles);
        overrun = static_cast<std::uint32_t>(lfc_.state().overrun_obstacles);
        leader_pos_W_m_ = ideal;
        const bool ended = t_s >= cfg_.mission_duration_s;
        metrics_updated_ = track_mission(p, n, ended);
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
  if (overrun > 0 && ref_.obstacles_overrun == 0) ++ref_.overrun_events;
  ref_.obstacles_overrun = overrun;
  ref_.mocap = m;
  if (!m.vel_valid) ref_.mocap.vel_W_mps = Arr3{};
  ref_.stamp_ns = now_ns;
}

bool ReferenceStage::track_mission(const Eigen::Vector3d& p_W_m, std::size_t n_obstacles, bool mission_ended) noexcept {
  if (metrics_.samples > 0 && mission_complete_) return false;  // frozen at the end
  const double err = (p_W_m - leader_pos_W_m_).norm();
  bool leader_in_zone = false;
  for (std::size_t i = 0; i < n_obstacles; ++i) {
    metrics_.min_clearance_m = std::min(metrics_.min_clearance_m, obstacles_[i].clearance_m(p_W_m));
    leader_in_zone = leader_in_zone || obstacles_[i].zone_contains(leader_pos_W_m_);
  }
  metrics_.flown = true;
  if (cfg_.fleet.enabled()) {
    for (std::size_t j = 0; j < fleet_judgement_.members; ++j) {
      metrics_.min_neighbour_distance_m =
          std::min(metrics_.min_neighbour_distance_m, (fleet_members_[j].pos_W_m - p_W_m).norm());
    }
    if (fleet_judgement_.stale > 0) ++metrics_.stale_neighbour_steps;
    if (fleet_judgement_.never_heard > 0) ++metrics_.unheard_neighbour_steps;
  }
  if (lfc_.state().barrier_active > 0) ++metrics_.barrier_steps;
  if (lfc_.state().overrun_obstacles > 0) ++metrics_.overrun_steps;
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
  return true;
}

}  // namespace lfc::lfcd
