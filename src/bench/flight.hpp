#pragma once
// Stage B flying (lfc-bench --daemon LFCD --vehicle LFC_SIM): lfcd armed in MISSION, with the
// tracking arithmetic, the state machine and the obstacle field in the measured chain, on a
// simulated vehicle that answers as flight controller and ESCs (lfc-sim, a separate process on
// lfcd's bus: vcan0, or the DroneCAN UDP multicast bus mcast:B on a kernel without CAN) and is
// also the mocap system lfcd flies on.
//
// The two configurations are derived from the ones given, into the run's temporary folder:
//   lfcd.yaml  the daemon's config with mission_duration_s long enough for the whole run (so the
//              vehicle is in MISSION in every stage-B slice) and its flight log in the folder;
//   sim.yaml   the vehicle's config with lfcd's mission as its scenario, lfcd's `dds` section
//              (domain, QoS file, topics: one schema, so they agree by construction; the
//              vehicle's own dds.security is kept), lfcd's bus (can.interface, mcast_*), and
//              mocap.latency_ms 0: a pose's header stamp is then its send instant, as the
//              benchmark's own publisher stamps it (the stages are measured from it).
// The flight is commanded through one `lfc-topic command` session (arm, takeoff, start_trajectory,
// land), as an operator does, and followed in lfcd's log ("transition A -> B").
//
// Not RT-safe (files, processes, polling); the orchestrator's thread only.

#include "process.hpp"

#include <cstddef>
#include <memory>
#include <string>

namespace lfc::bench {

struct FlightSetup {
  std::string daemon_config;   // lfcd's --config as given
  std::string vehicle_config;  // lfc-sim's --config as given
  std::string tmpdir;          // where the derived files go
  double mission_s = 0.0;      // lfcd's mission_duration_s
};

struct FlightConfigs {
  std::string lfcd_yaml;      // tmpdir/lfcd.yaml
  std::string sim_yaml;       // tmpdir/sim.yaml
  std::string mission;        // lfcd's `mission` (start_trajectory --trajectory)
  std::string command_topic;  // lfcd's dds.topics.command
};

/// Writes the two derived configurations (see above). Throws std::runtime_error naming the file
/// and the key when a file cannot be read or written or lacks `mission`, `dds` or `can.interface`.
FlightConfigs write_flight_configs(const FlightSetup& setup);

/// One `lfc-topic command` session on lfcd's command topic: a command per line on its stdin,
/// its "ack request_id N: ..." lines read back from its output file.
class CommandSession {
 public:
  /// Starts `topic_tool --config lfcd_yaml command TOPIC` and waits (up to 30 s) for its "ready"
  /// line; throws std::runtime_error with its output when it ends or is not ready.
  CommandSession(const std::string& topic_tool, const FlightConfigs& configs, const std::string& tmpdir);
  /// Sends "KIND [OPTIONS] --request-id N" and waits up to timeout_ms for its ack. True when
  /// accepted; `reply` gets the ack line (or why there was none).
  bool command(const std::string& kind_and_options, int timeout_ms, std::string& reply);

 private:
  std::string out_file_;
  std::unique_ptr<Child> child_;
  unsigned request_ = 100;
  unsigned lines_ = 0;
};

/// The first line of `path` containing `needle` ("" when none or no file).
std::string line_with(const std::string& path, const std::string& needle);
/// How many lines of `path` contain `needle` (0 when no file).
std::size_t lines_with(const std::string& path, const std::string& needle);

}  // namespace lfc::bench
