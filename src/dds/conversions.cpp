#include "lfc/dds/conversions.hpp"

#include "lfc/common/clock.hpp"

#include <cmath>

namespace lfc::dds {
namespace {

constexpr std::int64_t kNs = 1'000'000'000LL;

geometry_msgs::msg::Point point(const Eigen::Vector3d& v) {
  geometry_msgs::msg::Point p;
  p.x(v.x());
  p.y(v.y());
  p.z(v.z());
  return p;
}
geometry_msgs::msg::Vector3 vec(const Eigen::Vector3d& v) {
  geometry_msgs::msg::Vector3 p;
  p.x(v.x());
  p.y(v.y());
  p.z(v.z());
  return p;
}
geometry_msgs::msg::Quaternion quat(const Eigen::Quaterniond& q) {
  geometry_msgs::msg::Quaternion m;
  m.x(q.x());
  m.y(q.y());
  m.z(q.z());
  m.w(q.w());
  return m;
}
geometry_msgs::msg::Point point(const Vec3& v) { return point(lfc::eig(v)); }
geometry_msgs::msg::Vector3 vec(const Vec3& v) { return vec(lfc::eig(v)); }
geometry_msgs::msg::Quaternion quat(const Quat& q) { return quat(lfc::eigq(q)); }
Eigen::Vector3d eig(const geometry_msgs::msg::Point& p) { return {p.x(), p.y(), p.z()}; }
Eigen::Vector3d eig(const geometry_msgs::msg::Vector3& p) { return {p.x(), p.y(), p.z()}; }
Eigen::Quaterniond eig(const geometry_msgs::msg::Quaternion& q) { return {q.w(), q.x(), q.y(), q.z()}; }

void fill_header(std_msgs::msg::Header& h, std::int64_t mono_ns, const std::string& frame_id) {
  h.stamp(to_time_msg(mono_to_realtime_ns(mono_ns)));
  if (h.frame_id() != frame_id) h.frame_id(frame_id);
}

bool finite3(const Eigen::Vector3d& v) { return v.allFinite(); }
bool finite3(const geometry_msgs::msg::Point& p) { return finite3(eig(p)); }
bool finite3(const geometry_msgs::msg::Vector3& v) { return finite3(eig(v)); }

}  // namespace

builtin_interfaces::msg::Time to_time_msg(std::int64_t realtime_ns) noexcept {
  builtin_interfaces::msg::Time t;
  std::int64_t sec = realtime_ns / kNs;
  std::int64_t nsec = realtime_ns % kNs;
  if (nsec < 0) {
    nsec += kNs;
    --sec;
  }
  t.sec(static_cast<std::int32_t>(sec));
  t.nanosec(static_cast<std::uint32_t>(nsec));
  return t;
}

std::int64_t from_time_msg(const builtin_interfaces::msg::Time& t) noexcept {
  return static_cast<std::int64_t>(t.sec()) * kNs + static_cast<std::int64_t>(t.nanosec());
}

std::int64_t mono_to_realtime_ns(std::int64_t mono_ns) noexcept {
  const std::int64_t m = lfc::mono_now_ns();
  const std::int64_t r = lfc::realtime_now_ns();
  return mono_ns + (r - m);
}

std::int64_t realtime_to_mono_ns(std::int64_t realtime_ns) noexcept {
  const std::int64_t m = lfc::mono_now_ns();
  const std::int64_t r = lfc::realtime_now_ns();
  return realtime_ns - (r - m);
}

mocap::RawPose raw_pose_from_msg(const geometry_msgs::msg::PoseStamped& m, std::int64_t receive_mono_ns,
                          std::int64_t receive_realtime_ns) noexcept {
  mocap::RawPose r;
  r.pos_m = eig(m.pose().position());
  r.q = eig(m.pose().orientation());
  r.capture_realtime_ns = from_time_msg(m.header().stamp());
  r.receive_mono_ns = receive_mono_ns;
  r.receive_realtime_ns = receive_realtime_ns;
  return r;
}

void to_msg(const Eigen::Vector3d& pos_W_m, const Eigen::Quaterniond& q_WB, std::int64_t stamp_realtime_ns,
            const std::string& frame_id, geometry_msgs::msg::PoseStamped& m) {
  m.header().stamp(to_time_msg(stamp_realtime_ns));
  if (m.header().frame_id() != frame_id) m.header().frame_id(frame_id);
  m.pose().position(point(pos_W_m));
  m.pose().orientation(quat(q_WB));
}

const char* obstacles_from_msg(const lfc_msgs::msg::ObstacleArray& m, ObstacleSet& out) noexcept {
  out.count = 0;
  out.stamp_ns = realtime_to_mono_ns(from_time_msg(m.header().stamp()));
  static constexpr const char* kTooMany = "more obstacles than the 32 supported";
  static constexpr const char* kBad[] = {
      "an obstacle has a non-finite position or velocity",
      "an obstacle has an unknown shape (0 cylinder, 1 sphere)",
      "an obstacle's radius_m must be finite and > 0",
      "a cylinder's height_m must be finite and > 0",
      "an obstacle's detection_radius_m must be finite and >= radius_m",
      "an obstacle's zone_gain_mps must be finite and zone_extent_m finite and > 0",
  };
  if (m.obstacles().size() > kMaxObstacles) return kTooMany;
  for (const auto& o : m.obstacles()) {
    Obstacle s;
    s.id = o.id();
    s.pos_W_m = arr(eig(o.position_m()));
    s.vel_W_mps = arr(eig(o.velocity_mps()));
    s.radius_m = o.radius_m();
    s.height_m = o.height_m();
    s.detection_radius_m = o.detection_radius_m();
    s.zone_gain_mps = arr(eig(o.zone_gain_mps()));
    s.zone_extent_m = arr(eig(o.zone_extent_m()));
    s.stamp_ns = realtime_to_mono_ns(from_time_msg(o.header().stamp()));
    if (!finite3(o.position_m()) || !finite3(o.velocity_mps())) return kBad[0];
    if (o.shape() > 1) return kBad[1];
    s.shape = static_cast<ObstacleShape>(o.shape());
    if (!std::isfinite(s.radius_m) || s.radius_m <= 0.0) return kBad[2];
    if (s.shape == ObstacleShape::Cylinder && (!std::isfinite(s.height_m) || s.height_m <= 0.0)) return kBad[3];
    if (!std::isfinite(s.detection_radius_m) || s.detection_radius_m < s.radius_m) return kBad[4];
    if (!finite3(o.zone_gain_mps()) || !finite3(o.zone_extent_m()) || (eig(o.zone_extent_m()).array() <= 0.0).any()) {
      return kBad[5];
    }
    out.items[out.count++] = s;
  }
  return nullptr;
}

void to_msg(const ObstacleSet& in, const std::string& frame_id, lfc_msgs::msg::ObstacleArray& m) {
  fill_header(m.header(), in.stamp_ns, frame_id);
  m.obstacles().resize(in.count);
  for (std::size_t i = 0; i < in.count; ++i) {
    const Obstacle& s = in.items[i];
    lfc_msgs::msg::Obstacle& o = m.obstacles()[i];
    fill_header(o.header(), s.stamp_ns, frame_id);
    o.id(s.id);
    o.position_m(point(lfc::eig(s.pos_W_m)));
    o.velocity_mps(vec(lfc::eig(s.vel_W_mps)));
    o.shape(static_cast<std::uint8_t>(s.shape));
    o.radius_m(s.radius_m);
    o.height_m(s.height_m);
    o.detection_radius_m(s.detection_radius_m);
    o.zone_gain_mps(vec(lfc::eig(s.zone_gain_mps)));
    o.zone_extent_m(vec(lfc::eig(s.zone_extent_m)));
  }
}

command::CommandRequest command_from_msg(const lfc_msgs::msg::Command& m, std::int64_t receive_mono_ns) noexcept {
  command::CommandRequest c;
  c.request_id = m.request_id();
  c.client_id = m.client_id();
  c.stamp_ns = from_time_msg(m.stamp());
  c.raw_kind = m.kind();
  c.kind = (m.kind() >= 1 && m.kind() <= 7) ? static_cast<command::CommandKind>(m.kind()) : command::CommandKind::Unknown;
  c.altitude_m = m.altitude_m();
  c.trajectory.assign(std::string_view(m.trajectory().c_str()));
  c.target_W_m = arr(eig(m.target_m()));
  c.speed_mps = m.speed_mps();
  c.duration_s = m.duration_s();
  c.receive_stamp_ns = receive_mono_ns;
  return c;
}

void to_msg(const command::CommandRequest& in, lfc_msgs::msg::Command& m) {
  m.stamp(to_time_msg(in.stamp_ns != 0 ? in.stamp_ns : lfc::realtime_now_ns()));
  m.request_id(in.request_id);
  m.client_id(in.client_id);
  m.kind(in.raw_kind != 0 ? in.raw_kind : static_cast<std::uint8_t>(in.kind));
  m.altitude_m(in.altitude_m);
  m.trajectory(std::string(in.trajectory.view()));
  m.target_m(point(lfc::eig(in.target_W_m)));
  m.speed_mps(in.speed_mps);
  m.duration_s(in.duration_s);
}

void to_msg(const command::CommandAck& in, lfc_msgs::msg::CommandAck& m) {
  m.stamp(to_time_msg(lfc::realtime_now_ns()));
  m.request_id(in.request_id);
  m.client_id(in.client_id);
  m.kind(in.raw_kind);
  m.accepted(in.accepted);
  m.reason(std::string(in.reason.view()));
}

command::CommandAck ack_from_msg(const lfc_msgs::msg::CommandAck& m) {
  command::CommandAck a;
  a.request_id = m.request_id();
  a.client_id = m.client_id();
  a.raw_kind = m.kind();
  a.accepted = m.accepted();
  a.reason.assign(std::string_view(m.reason().c_str()));
  return a;
}

void to_msg(const StateOut& in, const std::string& world_frame_id, const std::string& body_frame_id,
            nav_msgs::msg::Odometry& m) {
  fill_header(m.header(), in.stamp_ns, world_frame_id);
  if (m.child_frame_id() != body_frame_id) m.child_frame_id(body_frame_id);
  m.pose().pose().position(point(in.pos_W_m));
  m.pose().pose().orientation(quat(in.q_WB));
  const Eigen::Vector3d vel_B = lfc::eigq(in.q_WB).conjugate() * lfc::eig(in.vel_W_mps);
  m.twist().twist().linear(vec(vel_B));
  m.twist().twist().angular(vec(in.omega_B_radps));
}

StateOut state_from_msg(const nav_msgs::msg::Odometry& m) {
  StateOut s;
  s.stamp_ns = realtime_to_mono_ns(from_time_msg(m.header().stamp()));
  const Eigen::Quaterniond q_WB = eig(m.pose().pose().orientation());
  s.pos_W_m = arr(eig(m.pose().pose().position()));
  s.q_WB = arrq(q_WB);
  s.vel_W_mps = arr(q_WB * eig(m.twist().twist().linear()));
  s.omega_B_radps = arr(eig(m.twist().twist().angular()));
  return s;
}

void to_msg(const ReferenceOut& in, const std::string& frame_id, lfc_msgs::msg::Reference& m) {
  fill_header(m.header(), in.stamp_ns, frame_id);
  m.position_m(point(in.pos_W_m));
  m.velocity_mps(vec(in.vel_W_mps));
  m.acceleration_mps2(vec(in.acc_W_mps2));
  m.yaw_rad(in.yaw_rad);
  m.ideal_position_m(point(in.ideal_pos_W_m));
  m.ideal_velocity_mps(vec(in.ideal_vel_W_mps));
  m.obstacle_velocity_mps(vec(in.obstacle_vel_W_mps));
  m.obstacles_in_zone(in.obstacles_in_zone);
}

void to_msg(const SetpointOut& in, const std::string& frame_id, lfc_msgs::msg::PositionSetpoint& m) {
  fill_header(m.header(), in.stamp_ns, frame_id);
  m.thrust_n(in.thrust_N);
  m.attitude(quat(in.q_WB_des));
  m.force_w_n(vec(in.force_W_N));
  m.yaw_rate_radps(in.yaw_rate_radps);
  m.saturated(in.saturated);
}

void to_msg(const FlightModeOut& in, lfc_msgs::msg::FlightMode& m) {
  m.stamp(to_time_msg(mono_to_realtime_ns(in.stamp_ns)));
  m.mode(static_cast<std::uint8_t>(in.mode));
  m.name(std::string(to_string(in.mode)));
  m.reason(std::string(in.reason.view()));
}

void to_msg(const HealthOut& in, lfc_msgs::msg::Health& m) {
  fill_header(m.header(), in.stamp_ns, "");
  m.threads().resize(std::min<std::size_t>(in.thread_count, in.threads.size()));
  for (std::size_t i = 0; i < m.threads().size(); ++i) {
    const ThreadStatsOut& t = in.threads[i];
    auto& o = m.threads()[i];
    o.name(std::string(t.name.view()));
    o.period_s(t.period_s);
    o.cycles(t.cycles);
    o.deadline_misses(t.deadline_misses);
    o.wakeup_latency_mean_us(t.wakeup_latency_mean_us);
    o.wakeup_latency_max_us(t.wakeup_latency_max_us);
    o.exec_time_max_us(t.exec_time_max_us);
    o.faults(t.faults);
  }
  m.can_nodes().resize(std::min<std::size_t>(in.can_node_count, in.can_nodes.size()));
  for (std::size_t i = 0; i < m.can_nodes().size(); ++i) {
    const CanNodeOut& c = in.can_nodes[i];
    auto& o = m.can_nodes()[i];
    o.node_id(c.node_id);
    o.health(c.health);
    o.mode(c.mode);
    o.uptime_sec(c.uptime_sec);
    o.age_s(c.age_s);
    o.online(c.online);
  }
  m.escs().resize(std::min<std::size_t>(in.esc_count, in.escs.size()));
  for (std::size_t i = 0; i < m.escs().size(); ++i) {
    const EscReport& e = in.escs[i];
    auto& o = m.escs()[i];
    o.esc_index(e.esc_index);
    o.error_count(e.error_count);
    o.voltage_v(e.voltage_V);
    o.current_a(e.current_A);
    o.temperature_k(e.temperature_K);
    o.rpm(e.rpm);
    o.power_rating_pct(e.power_rating_pct);
    o.age_s(static_cast<double>(e.age_ns) * 1e-9);
    o.online(e.online);
  }
  auto& mo = m.mocap();
  mo.rate_hz(in.mocap.rate_hz);
  mo.rate_ok(in.mocap.rate_ok);
  mo.age_ms(in.mocap.age_ms);
  mo.latency_ms(in.mocap.latency_ms);
  mo.received(in.mocap.received);
  mo.accepted(in.mocap.accepted);
  mo.rejected_nan(in.mocap.rejected_nan);
  mo.rejected_stale(in.mocap.rejected_stale);
  mo.rejected_out_of_order(in.mocap.rejected_out_of_order);
  mo.rejected_jump(in.mocap.rejected_jump);
  mo.rejected_future(in.mocap.rejected_future);
  m.faults(in.faults);
  m.fault_text(std::string(in.fault_text.view()));
}

// --- enum names (types.hpp) -------------------------------------------------------------------

std::string_view to_string(FlightModeKind m) noexcept {
  switch (m) {
    case FlightModeKind::Disarmed: return "DISARMED";
    case FlightModeKind::Armed: return "ARMED";
    case FlightModeKind::Takeoff: return "TAKEOFF";
    case FlightModeKind::Hover: return "HOVER";
    case FlightModeKind::Trajectory: return "TRAJECTORY";
    case FlightModeKind::Landing: return "LANDING";
    case FlightModeKind::Failsafe: return "FAILSAFE";
    case FlightModeKind::Killed: return "KILLED";
  }
  return "UNKNOWN";
}

}  // namespace lfc::dds
