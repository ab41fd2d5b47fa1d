#pragma once
// lfcd's telemetry thread (not real-time): drains the RT threads' buffers and publishes on DDS
// (lfc::dds::TelemetryPublisher): odom/pose from MocapState, reference, setpoint, the flight
// mode (on every transition, with its reason, and once a second), health (threads, ESCs, mocap
// counters) twice a second. Every transition is also logged with its reason.
// Threading: its own std::thread at telemetry.rate_hz; start()/stop() from main.

#include "lfc/dds/mocap_reader.hpp"
#include "lfc/dds/telemetry_publisher.hpp"
#include "lfc/lfcd/daemon_config.hpp"
#include "lfc/lfcd/shared_state.hpp"
#include "lfc/rt/deadline_monitor.hpp"
#include "lfc/rt/latest_value.hpp"
#include "threads/reference_generator/reference_generator.hpp"

#include <atomic>
#include <fstream>
#include <thread>
#include <vector>

namespace lfc::lfcd {

class Telemetry {
 public:
  struct Sources {
    rt::LatestValue<MocapState>& mocap;
    rt::LatestValue<ReferenceState>& reference;
    rt::LatestValue<AttitudeCommand>& command;
    rt::LatestValue<BusHealth>& bus;
    TransitionQueue& transitions;
    rt::LatestValue<ObstacleSet>& obstacles;
    const dds::MocapReader& mocap_reader;
    std::vector<const rt::ThreadMonitor*> monitors;
  };
  Telemetry(dds::Participant& participant, const DaemonConfig& config, Sources sources);
  ~Telemetry();
  Telemetry(const Telemetry&) = delete;
  Telemetry& operator=(const Telemetry&) = delete;

  void start();
  void stop();
  /// Drains pending transitions once more (call after the RT threads stopped).
  void flush();
  [[nodiscard]] flight::State last_state() const noexcept { return last_state_.load(); }

 private:
  void loop();
  void publish_mode(const ReferenceState& r, flight::Reason reason);
  void publish_health(std::int64_t now_ns);
  void write_row(std::int64_t now_ns, const ReferenceState& r, const AttitudeCommand& c);

  const DaemonConfig& cfg_;
  Sources src_;
  dds::TelemetryPublisher pub_;
  std::atomic<bool> stop_{false};
  std::atomic<flight::State> last_state_{flight::State::kDisarmed};
  std::uint32_t overrun_events_logged_ = 0;  ///< ReferenceState::overrun_events already warned of
  std::thread thread_;
  std::ofstream csv_;
  std::int64_t csv_t0_ns_ = 0;
};

}  // namespace lfc::lfcd
