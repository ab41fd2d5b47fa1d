#include "lfc/dds/telemetry_publisher.hpp"

namespace lfc::dds {

TelemetryPublisher::TelemetryPublisher(Participant& p, const DdsConfig& cfg)
    : world_(cfg.world_frame_id),
      body_(cfg.body_frame_id),
      odom_(p, cfg.topics.odom, QosClass::Stream),
      pose_(p, cfg.topics.pose, QosClass::Stream),
      reference_(p, cfg.topics.reference, QosClass::Stream),
      setpoint_(p, cfg.topics.setpoint, QosClass::Stream),
      mode_(p, cfg.topics.mode, QosClass::State),
      health_(p, cfg.topics.health, QosClass::State) {}

bool TelemetryPublisher::publish(const StateOut& s) {
  const bool a = odom_.publish(s, world_, body_);
  const bool b = pose_.publish(eig(s.pos_W_m), eigq(s.q_WB), mono_to_realtime_ns(s.stamp_ns), world_);
  return a && b;
}
bool TelemetryPublisher::publish(const ReferenceOut& r) { return reference_.publish(r, world_); }
bool TelemetryPublisher::publish(const SetpointOut& s) { return setpoint_.publish(s, world_); }
bool TelemetryPublisher::publish(const FlightModeOut& m) { return mode_.publish(m); }
bool TelemetryPublisher::publish(const HealthOut& h) { return health_.publish(h); }

}  // namespace lfc::dds
