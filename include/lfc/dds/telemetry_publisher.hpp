#pragma once
// The daemon's outputs on DDS, for its non-RT telemetry thread: value types in (types.hpp),
// ROS 2 messages out. Each TypedPublisher reuses one message object, so steady-state
// publishing allocates only inside Fast DDS.
//
//   rt/lfc/odom       nav_msgs/msg/Odometry           stream   (vehicle state)
//   rt/lfc/pose       geometry_msgs/msg/PoseStamped   stream   (same pose, for RViz/Foxglove)
//   rt/lfc/reference  lfc_msgs/msg/Reference          stream
//   rt/lfc/setpoint   lfc_msgs/msg/PositionSetpoint   stream
//   rt/lfc/mode       lfc_msgs/msg/FlightMode         state    (reliable, transient local)
//   rt/lfc/health     lfc_msgs/msg/Health             state
//
// Not RT-safe (Fast DDS write locks and may allocate); call from the telemetry thread, which
// drains the RT threads' latest-value buffers. Construction throws DdsError. Not copyable.

#include "lfc/dds/config.hpp"
#include "lfc/dds/conversions.hpp"
#include "lfc/dds/entities.hpp"

#include "geometry_msgs/msg/PoseStampedPubSubTypes.h"
#include "lfc_msgs/msg/FlightModePubSubTypes.h"
#include "lfc_msgs/msg/HealthPubSubTypes.h"
#include "lfc_msgs/msg/PositionSetpointPubSubTypes.h"
#include "lfc_msgs/msg/ReferencePubSubTypes.h"
#include "nav_msgs/msg/OdometryPubSubTypes.h"

#include <utility>

namespace lfc::dds {

/// One topic's writer plus its reusable message: publish(value, extra to_msg args...).
template <class PubSubT>
class TypedPublisher {
 public:
  using Msg = typename PubSubT::type;
  TypedPublisher(Participant& p, const std::string& topic, QosClass qos) : writer_(p, topic, qos) {}
  template <class In, class... Args>
  bool publish(const In& in, Args&&... args) {
    to_msg(in, std::forward<Args>(args)..., msg_);
    return writer_.write(msg_);
  }
  /// Publishes a message built by the caller.
  bool publish_msg(const Msg& m) { return writer_.write(m); }
  [[nodiscard]] Writer<PubSubT>& writer() noexcept { return writer_; }

 private:
  Writer<PubSubT> writer_;
  Msg msg_;
};

class TelemetryPublisher {
 public:
  TelemetryPublisher(Participant& p, const DdsConfig& cfg);
  bool publish(const StateOut& s);        // odom and pose
  bool publish(const ReferenceOut& r);
  bool publish(const SetpointOut& s);
  bool publish(const FlightModeOut& m);
  bool publish(const HealthOut& h);

 private:
  std::string world_;
  std::string body_;
  TypedPublisher<nav_msgs::msg::OdometryPubSubType> odom_;
  TypedPublisher<geometry_msgs::msg::PoseStampedPubSubType> pose_;
  TypedPublisher<lfc_msgs::msg::ReferencePubSubType> reference_;
  TypedPublisher<lfc_msgs::msg::PositionSetpointPubSubType> setpoint_;
  TypedPublisher<lfc_msgs::msg::FlightModePubSubType> mode_;
  TypedPublisher<lfc_msgs::msg::HealthPubSubType> health_;
};

}  // namespace lfc::dds
