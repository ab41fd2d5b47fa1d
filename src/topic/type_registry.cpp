// The type table and the field walker behind it. One `fields(v, m)` per message lists its
// members in IDL order; visitors (text, CSV, example filling) walk any message through it, so a
// field's name is written down once.
#include "lfc/topic/type_registry.hpp"

#include "lfc/common/json.hpp"
#include "lfc/dds/idl_text.hpp"

#include "builtin_interfaces/msg/TimePubSubTypes.h"
#include "geometry_msgs/msg/PointPubSubTypes.h"
#include "geometry_msgs/msg/PosePubSubTypes.h"
#include "geometry_msgs/msg/PoseStampedPubSubTypes.h"
#include "geometry_msgs/msg/PoseWithCovariancePubSubTypes.h"
#include "geometry_msgs/msg/QuaternionPubSubTypes.h"
#include "geometry_msgs/msg/TwistPubSubTypes.h"
#include "geometry_msgs/msg/TwistWithCovariancePubSubTypes.h"
#include "geometry_msgs/msg/Vector3PubSubTypes.h"
#include "lfc_msgs/msg/CanNodeStatusPubSubTypes.h"
#include "lfc_msgs/msg/CommandPubSubTypes.h"
#include "lfc_msgs/msg/CommandAckPubSubTypes.h"
#include "lfc_msgs/msg/EscStatusPubSubTypes.h"
#include "lfc_msgs/msg/FleetCommandPubSubTypes.h"
#include "lfc_msgs/msg/FlightModePubSubTypes.h"
#include "lfc_msgs/msg/HealthPubSubTypes.h"
#include "lfc_msgs/msg/MocapStatusPubSubTypes.h"
#include "lfc_msgs/msg/ObstaclePubSubTypes.h"
#include "lfc_msgs/msg/ObstacleArrayPubSubTypes.h"
#include "lfc_msgs/msg/PositionSetpointPubSubTypes.h"
#include "lfc_msgs/msg/ReferencePubSubTypes.h"
#include "lfc_msgs/msg/ThreadStatusPubSubTypes.h"
#include "nav_msgs/msg/OdometryPubSubTypes.h"
#include "std_msgs/msg/HeaderPubSubTypes.h"

#include <fastdds/rtps/common/SerializedPayload.h>

#include <array>
#include <charconv>
#include <cmath>
#include <cstring>
#include <set>
#include <sstream>
#include <type_traits>

namespace lfc::dds {
namespace {

namespace gm = geometry_msgs::msg;
namespace lm = lfc_msgs::msg;

// --- member lists, IDL order --------------------------------------------------------------------
// M is the message type, const or not; v.field(name, member) recurses into nested messages.

#define LFC_FIELDS(Type) \
  template <class V, class M> \
  requires std::is_same_v<std::remove_const_t<M>, Type> void fields(V& v, M& m)

LFC_FIELDS(builtin_interfaces::msg::Time) { v.field("sec", m.sec()); v.field("nanosec", m.nanosec()); }
LFC_FIELDS(std_msgs::msg::Header) { v.field("stamp", m.stamp()); v.field("frame_id", m.frame_id()); }
LFC_FIELDS(gm::Point) { v.field("x", m.x()); v.field("y", m.y()); v.field("z", m.z()); }
LFC_FIELDS(gm::Vector3) { v.field("x", m.x()); v.field("y", m.y()); v.field("z", m.z()); }
LFC_FIELDS(gm::Quaternion) {
  v.field("x", m.x()); v.field("y", m.y()); v.field("z", m.z()); v.field("w", m.w());
}
LFC_FIELDS(gm::Pose) { v.field("position", m.position()); v.field("orientation", m.orientation()); }
LFC_FIELDS(gm::PoseStamped) { v.field("header", m.header()); v.field("pose", m.pose()); }
LFC_FIELDS(gm::Twist) { v.field("linear", m.linear()); v.field("angular", m.angular()); }
LFC_FIELDS(gm::PoseWithCovariance) { v.field("pose", m.pose()); v.field("covariance", m.covariance()); }
LFC_FIELDS(gm::TwistWithCovariance) { v.field("twist", m.twist()); v.field("covariance", m.covariance()); }
LFC_FIELDS(nav_msgs::msg::Odometry) {
  v.field("header", m.header()); v.field("child_frame_id", m.child_frame_id());
  v.field("pose", m.pose()); v.field("twist", m.twist());
}
LFC_FIELDS(lm::Obstacle) {
  v.field("header", m.header()); v.field("id", m.id()); v.field("position_m", m.position_m());
  v.field("velocity_mps", m.velocity_mps()); v.field("shape", m.shape()); v.field("radius_m", m.radius_m());
  v.field("height_m", m.height_m()); v.field("detection_radius_m", m.detection_radius_m());
  v.field("zone_gain_mps", m.zone_gain_mps()); v.field("zone_extent_m", m.zone_extent_m());
}
LFC_FIELDS(lm::ObstacleArray) { v.field("header", m.header()); v.field("obstacles", m.obstacles()); }
LFC_FIELDS(lm::Command) {
  v.field("stamp", m.stamp()); v.field("request_id", m.request_id()); v.field("client_id", m.client_id());
  v.field("kind", m.kind()); v.field("altitude_m", m.altitude_m()); v.field("trajectory", m.trajectory()); v.field("target_m", m.target_m());
  v.field("speed_mps", m.speed_mps()); v.field("duration_s", m.duration_s());
}
LFC_FIELDS(lm::FleetCommand) {
  v.field("command", m.command()); v.field("start_time", m.start_time()); v.field("vehicles", m.vehicles());
}
LFC_FIELDS(lm::CommandAck) {
  v.field("stamp", m.stamp()); v.field("request_id", m.request_id()); v.field("client_id", m.client_id());
  v.field("kind", m.kind()); v.field("accepted", m.accepted()); v.field("reason", m.reason());
}
LFC_FIELDS(lm::Reference) {
  v.field("header", m.header()); v.field("position_m", m.position_m()); v.field("velocity_mps", m.velocity_mps());
  v.field("acceleration_mps2", m.acceleration_mps2()); v.field("yaw_rad", m.yaw_rad());
  v.field("ideal_position_m", m.ideal_position_m()); v.field("ideal_velocity_mps", m.ideal_velocity_mps());
  v.field("obstacle_velocity_mps", m.obstacle_velocity_mps()); v.field("obstacles_in_zone", m.obstacles_in_zone());
}
LFC_FIELDS(lm::PositionSetpoint) {
  v.field("header", m.header()); v.field("thrust_n", m.thrust_n()); v.field("attitude", m.attitude());
  v.field("force_w_n", m.force_w_n()); v.field("yaw_rate_radps", m.yaw_rate_radps()); v.field("saturated", m.saturated());
}
LFC_FIELDS(lm::FlightMode) {
  v.field("stamp", m.stamp()); v.field("mode", m.mode()); v.field("name", m.name()); v.field("reason", m.reason());
}
LFC_FIELDS(lm::ThreadStatus) {
  v.field("name", m.name()); v.field("period_s", m.period_s()); v.field("cycles", m.cycles());
  v.field("deadline_misses", m.deadline_misses()); v.field("wakeup_latency_mean_us", m.wakeup_latency_mean_us());
  v.field("wakeup_latency_max_us", m.wakeup_latency_max_us()); v.field("exec_time_max_us", m.exec_time_max_us());
  v.field("faults", m.faults());
}
LFC_FIELDS(lm::CanNodeStatus) {
  v.field("node_id", m.node_id()); v.field("health", m.health()); v.field("mode", m.mode());
  v.field("uptime_sec", m.uptime_sec()); v.field("age_s", m.age_s()); v.field("online", m.online());
}
LFC_FIELDS(lm::EscStatus) {
  v.field("esc_index", m.esc_index()); v.field("error_count", m.error_count()); v.field("voltage_v", m.voltage_v());
  v.field("current_a", m.current_a()); v.field("temperature_k", m.temperature_k()); v.field("rpm", m.rpm());
  v.field("power_rating_pct", m.power_rating_pct()); v.field("age_s", m.age_s()); v.field("online", m.online());
}
LFC_FIELDS(lm::MocapStatus) {
  v.field("rate_hz", m.rate_hz()); v.field("rate_ok", m.rate_ok()); v.field("age_ms", m.age_ms());
  v.field("latency_ms", m.latency_ms()); v.field("received", m.received()); v.field("accepted", m.accepted());
  v.field("rejected_nan", m.rejected_nan()); v.field("rejected_stale", m.rejected_stale());
  v.field("rejected_out_of_order", m.rejected_out_of_order()); v.field("rejected_jump", m.rejected_jump());
  v.field("rejected_future", m.rejected_future());
}
LFC_FIELDS(lm::Health) {
  v.field("header", m.header()); v.field("threads", m.threads()); v.field("can_nodes", m.can_nodes());
  v.field("escs", m.escs()); v.field("mocap", m.mocap()); v.field("faults", m.faults());
  v.field("fault_text", m.fault_text());
}
#undef LFC_FIELDS

template <class T> struct is_seq : std::false_type {};
template <class T> struct is_seq<std::vector<T>> : std::true_type {};
template <class T, std::size_t N> struct is_seq<std::array<T, N>> : std::true_type {};
template <class T> struct is_fixed_string : std::false_type {};
template <std::size_t N> struct is_fixed_string<eprosima::fastrtps::fixed_string<N>> : std::true_type {};

template <class T>
constexpr bool is_leaf = std::is_arithmetic_v<T> || std::is_same_v<T, std::string> || is_fixed_string<T>::value;

/// The recursion shared by every visitor: Derived provides begin/end/begin_seq/end_seq/leaf
/// and may resize sequences in on_seq.
template <class Derived>
struct Walker {
  Derived& d() { return static_cast<Derived&>(*this); }
  template <class T>
  void field(std::string_view name, T&& x) {
    using U = std::remove_cvref_t<T>;
    if constexpr (is_leaf<U>) {
      d().leaf(name, x);
    } else if constexpr (is_seq<U>::value) {
      d().on_seq(x);
      d().begin_seq(name);
      std::size_t i = 0;
      for (auto&& e : x) {
        d().index(i++);
        field("", e);
      }
      d().end_seq();
    } else {
      d().begin(name);
      fields(d(), x);
      d().end();
    }
  }
  template <class S> void on_seq(S&) {}
  void index(std::size_t) {}
};

// --- text (plain; JSON through lfc::json) -------------------------------------------------------

void append_number(std::string& out, double v) {
  if (!std::isfinite(v)) {
    out += std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf");
    return;
  }
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

void append_quoted(std::string& out, std::string_view s) {
  out += '"';
  for (const char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned>(c));
          out += buf;
        } else {
          out += c;
        }
    }
  }
  out += '"';
}

/// TextStyle::Plain: `header: {stamp: {sec: 1, ...}}`, one line for humans (not JSON).
struct TextWriter : Walker<TextWriter> {
  std::string out;
  std::vector<bool> first{true};
  void sep_and_key(std::string_view name) {
    if (!first.back()) out += ", ";
    first.back() = false;
    if (!name.empty()) {
      out.append(name);
      out += ": ";
    }
  }
  void begin(std::string_view name) { open(name, '{'); }
  void end() { close('}'); }
  void begin_seq(std::string_view name) { open(name, '['); }
  void end_seq() { close(']'); }
  void open(std::string_view name, char c) {
    if (first.size() == 1 && name.empty() && out.empty() && c == '{') {
      out += c;  // the top-level message
    } else {
      sep_and_key(name);
      out += c;
    }
    first.push_back(true);
  }
  void close(char c) {
    first.pop_back();
    out += c;
  }
  template <class T>
  void leaf(std::string_view name, const T& x) {
    sep_and_key(name);
    using U = std::remove_cvref_t<T>;
    if constexpr (std::is_same_v<U, bool>) {
      out += x ? "true" : "false";
    } else if constexpr (std::is_floating_point_v<U>) {
      append_number(out, static_cast<double>(x));
    } else if constexpr (std::is_arithmetic_v<U>) {
      out += std::to_string(x);  // uint8 as a number, as ROS 2 tools print it
    } else if constexpr (std::is_same_v<U, std::string>) {
      append_quoted(out, x);
    } else {
      append_quoted(out, x.c_str());
    }
  }
};

/// TextStyle::Json: the message as an lfc::json document, keys exactly as the IDL fields. A
/// float32 field is taken as the double it widens to (as the plain text prints it); NaN/inf
/// become null (json::number).
struct JsonWriter : Walker<JsonWriter> {
  json::Json root;
  std::vector<json::Json*> open_;  ///< the objects and arrays being filled, innermost last
  /// Where the next value goes: the root, the next element of an array or a key of an object.
  json::Json& slot(std::string_view name) {
    if (open_.empty()) return root;
    json::Json& top = *open_.back();
    if (top.is_array()) {
      top.push_back(nullptr);
      return top.back();
    }
    return top[std::string(name)];
  }
  void begin(std::string_view name) { open(name, json::Json::object()); }
  void end() { open_.pop_back(); }
  void begin_seq(std::string_view name) { open(name, json::Json::array()); }
  void end_seq() { open_.pop_back(); }
  void open(std::string_view name, json::Json empty) {
    json::Json& s = slot(name);
    s = std::move(empty);
    open_.push_back(&s);
  }
  template <class T>
  void leaf(std::string_view name, const T& x) {
    json::Json& s = slot(name);
    using U = std::remove_cvref_t<T>;
    if constexpr (std::is_same_v<U, bool>) {
      s = x;
    } else if constexpr (std::is_floating_point_v<U>) {
      s = json::number(static_cast<double>(x));
    } else if constexpr (std::is_arithmetic_v<U> && std::is_signed_v<U>) {
      s = static_cast<std::int64_t>(x);
    } else if constexpr (std::is_arithmetic_v<U>) {
      s = static_cast<std::uint64_t>(x);  // uint8 as a number, as ROS 2 tools print it
    } else if constexpr (std::is_same_v<U, std::string>) {
      s = x;
    } else {
      s = std::string(x.c_str());
    }
  }
};

template <class M>
std::string text_of(const M& m, TextStyle s) {
  if (s == TextStyle::Json) {
    JsonWriter w;
    w.begin("");
    fields(w, m);
    w.end();
    return json::dump(w.root);
  }
  TextWriter w;
  w.begin("");
  fields(w, m);
  w.end();
  return w.out;
}

// --- CSV flattening -----------------------------------------------------------------------------

struct Flattener : Walker<Flattener> {
  std::vector<std::pair<std::string, std::string>>* out = nullptr;
  std::vector<std::string> path;
  std::vector<std::size_t> next_index;
  std::string prefix(std::string_view name) const {
    std::string p;
    for (const auto& s : path) {
      if (s.empty()) continue;
      p += s;
      p += '.';
    }
    p.append(name);
    return p;
  }
  void push(std::string_view name) { path.emplace_back(name); }
  void begin(std::string_view name) { push(name.empty() ? pending_index() : std::string(name)); }
  void end() { path.pop_back(); }
  void begin_seq(std::string_view name) { push(name.empty() ? pending_index() : std::string(name)); }
  void end_seq() { path.pop_back(); }
  std::string pending_index_value;
  void index(std::size_t i) { pending_index_value = std::to_string(i); }
  std::string pending_index() { return pending_index_value; }
  template <class T>
  void leaf(std::string_view name, const T& x) {
    TextWriter w;
    w.leaf("", x);
    std::string v = w.out;
    if (v.size() >= 2 && v.front() == '"') {
      // CSV: quote strings, doubling inner quotes.
      std::string q = "\"";
      for (const char c : std::string_view(v).substr(1, v.size() - 2)) q += c == '"' ? std::string("\"\"") : std::string(1, c);
      v = q + "\"";
    }
    out->emplace_back(prefix(name.empty() ? std::string_view(pending_index_value) : name), std::move(v));
  }
};

// --- example samples ----------------------------------------------------------------------------

struct Filler : Walker<Filler> {
  std::uint32_t n;
  explicit Filler(std::uint32_t seed) : n(seed * 1000u + 1u) {}
  void begin(std::string_view) {}
  void end() {}
  void begin_seq(std::string_view) {}
  void end_seq() {}
  template <class T> void on_seq(std::vector<T>& v) { v.resize(2); }
  template <class T, std::size_t N> void on_seq(std::array<T, N>&) {}
  template <class T>
  void leaf(std::string_view name, T& x) {
    ++n;
    using U = std::remove_cvref_t<T>;
    if constexpr (std::is_same_v<U, bool>) {
      x = (n % 2) == 1;
    } else if constexpr (std::is_floating_point_v<U>) {
      x = static_cast<U>(n) * 0.25 - 3.0;
    } else if constexpr (std::is_arithmetic_v<U>) {
      x = static_cast<U>(n % 100u);
    } else {
      x = std::string(name) + "_" + std::to_string(n);
    }
  }
};

template <class PubSubT>
TypeInfo make_info(const char* ros_name) {
  using M = typename PubSubT::type;
  TypeInfo t;
  t.ros_name = ros_name;
  PubSubT probe;
  t.dds_name = probe.getName();
  t.idl_path = std::string(ros_name) + ".idl";
  t.make_type = [] { return new PubSubT(); };
  t.to_text = [](const void* p, TextStyle s) { return text_of(*static_cast<const M*>(p), s); };
  t.flatten = [](const void* p, std::vector<std::pair<std::string, std::string>>& out) {
    Flattener f;
    f.out = &out;
    fields(f, *static_cast<const M*>(p));
  };
  t.fill_example = [](void* p, std::uint32_t seed) {
    Filler f(seed);
    fields(f, *static_cast<M*>(p));
  };
  return t;
}

}  // namespace

const std::vector<TypeInfo>& all_types() {
  static const std::vector<TypeInfo> types = {
      make_info<builtin_interfaces::msg::TimePubSubType>("builtin_interfaces/msg/Time"),
      make_info<gm::PointPubSubType>("geometry_msgs/msg/Point"),
      make_info<gm::PosePubSubType>("geometry_msgs/msg/Pose"),
      make_info<gm::PoseStampedPubSubType>("geometry_msgs/msg/PoseStamped"),
      make_info<gm::PoseWithCovariancePubSubType>("geometry_msgs/msg/PoseWithCovariance"),
      make_info<gm::QuaternionPubSubType>("geometry_msgs/msg/Quaternion"),
      make_info<gm::TwistPubSubType>("geometry_msgs/msg/Twist"),
      make_info<gm::TwistWithCovariancePubSubType>("geometry_msgs/msg/TwistWithCovariance"),
      make_info<gm::Vector3PubSubType>("geometry_msgs/msg/Vector3"),
      make_info<lm::CanNodeStatusPubSubType>("lfc_msgs/msg/CanNodeStatus"),
      make_info<lm::CommandPubSubType>("lfc_msgs/msg/Command"),
      make_info<lm::CommandAckPubSubType>("lfc_msgs/msg/CommandAck"),
      make_info<lm::EscStatusPubSubType>("lfc_msgs/msg/EscStatus"),
      make_info<lm::FleetCommandPubSubType>("lfc_msgs/msg/FleetCommand"),
      make_info<lm::FlightModePubSubType>("lfc_msgs/msg/FlightMode"),
      make_info<lm::HealthPubSubType>("lfc_msgs/msg/Health"),
      make_info<lm::MocapStatusPubSubType>("lfc_msgs/msg/MocapStatus"),
      make_info<lm::ObstaclePubSubType>("lfc_msgs/msg/Obstacle"),
      make_info<lm::ObstacleArrayPubSubType>("lfc_msgs/msg/ObstacleArray"),
      make_info<lm::PositionSetpointPubSubType>("lfc_msgs/msg/PositionSetpoint"),
      make_info<lm::ReferencePubSubType>("lfc_msgs/msg/Reference"),
      make_info<lm::ThreadStatusPubSubType>("lfc_msgs/msg/ThreadStatus"),
      make_info<nav_msgs::msg::OdometryPubSubType>("nav_msgs/msg/Odometry"),
      make_info<std_msgs::msg::HeaderPubSubType>("std_msgs/msg/Header"),
  };
  return types;
}

const TypeInfo* find_type_by_dds_name(std::string_view dds_name) {
  for (const auto& t : all_types()) {
    if (t.dds_name == dds_name) return &t;
  }
  return nullptr;
}

const TypeInfo* find_type_by_ros_name(std::string_view ros_name) {
  for (const auto& t : all_types()) {
    if (t.ros_name == ros_name) return &t;
    // "pkg/T" short form
    const auto slash = t.ros_name.find('/');
    const std::string shortname = t.ros_name.substr(0, slash) + t.ros_name.substr(t.ros_name.rfind('/'));
    if (shortname == ros_name) return &t;
  }
  return nullptr;
}

std::string ros2idl_schema(const TypeInfo& t) { return ros2idl_schema(t.ros_name); }

OwnedSample::OwnedSample(const TypeInfo& t) : info_(t), type_(t.make_type()), data_(type_->createData()) {}

OwnedSample::~OwnedSample() { type_->deleteData(data_); }

bool OwnedSample::serialize(std::vector<std::uint8_t>& out) const {
  const std::uint32_t size = type_->getSerializedSizeProvider(data_)();
  eprosima::fastrtps::rtps::SerializedPayload_t payload(size);
  if (!type_->serialize(data_, &payload)) return false;
  out.assign(payload.data, payload.data + payload.length);
  return true;
}

bool OwnedSample::deserialize(const std::uint8_t* data, std::size_t size) {
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(size));
  std::memcpy(payload.data, data, size);
  payload.length = static_cast<std::uint32_t>(size);
  try {
    return type_->deserialize(&payload, data_);
  } catch (...) {
    return false;  // fastcdr throws on truncated input
  }
}

std::vector<TopicSpec> daemon_topics(const TopicNames& n) {
  return {
      {n.mocap_pose, "geometry_msgs/msg/PoseStamped", QosClass::Stream, Direction::In,
       "header.frame_id: mocap world (ENU, or NED if dds.mocap.input_frame: ned); pose of body (FLU/FRD)",
       "mocap pose of the vehicle's rigid body (vrpn_mocap, mocap4ros2, motion_capture_tracking)"},
      {n.obstacles, "lfc_msgs/msg/ObstacleArray", QosClass::Stream, Direction::In, "world (ENU)",
       "obstacles and their detection zones"},
      {n.command, "lfc_msgs/msg/Command", QosClass::Command, Direction::In, "world (ENU) for target_m",
       "operator commands: arm, disarm, takeoff, land, start/stop trajectory, kill"},
      {n.command_ack, "lfc_msgs/msg/CommandAck", QosClass::Command, Direction::Out, "-",
       "accepted or rejected, with the reason, per request_id"},
      {n.odom, "nav_msgs/msg/Odometry", QosClass::Stream, Direction::Out,
       "pose: world (ENU); twist: child_frame_id body (FLU)", "vehicle state (latency-compensated mocap + filter)"},
      {n.pose, "geometry_msgs/msg/PoseStamped", QosClass::Stream, Direction::Out, "world (ENU), body FLU",
       "vehicle pose, for RViz/Foxglove"},
      {n.reference, "lfc_msgs/msg/Reference", QosClass::Stream, Direction::Out, "world (ENU)",
       "LFC reference and the ideal reference"},
      {n.setpoint, "lfc_msgs/msg/PositionSetpoint", QosClass::Stream, Direction::Out,
       "thrust along +z body (FLU); attitude q_WB", "position-loop output"},
      {n.mode, "lfc_msgs/msg/FlightMode", QosClass::State, Direction::Out, "-", "flight mode and reason"},
      {n.health, "lfc_msgs/msg/Health", QosClass::State, Direction::Out, "-",
       "thread deadlines, CAN nodes, ESCs, mocap rate and age"},
  };
}

}  // namespace lfc::dds
