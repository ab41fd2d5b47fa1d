#pragma once
// The `dds:` section of the daemon's YAML configuration, shared with lfc-topic so both use the
// same domain, QoS profile file and topic names. Read once at start-up (not RT-safe, throws
// lfc::config::ConfigError "file:line: dds.key: reason").
//
//   dds:
//     domain_id: 0                        # 0-232
//     qos_file: config/qos/lfc_qos.xml    # relative to the source tree or absolute
//     topic_prefix: rt/lfc                # rt/lfc/odom, rt/lfc/mode, ...
//     mocap:
//       topic: rt/vrpn_mocap/lfc1/pose    # geometry_msgs/msg/PoseStamped per rigid body
//       input_frame: enu                  # enu (ROS) | ned
//       stamp_mode: synced                # synced | estimate_offset | receive_time
//       ...                               # every mocap::MocapConfig field, same names and units
//     obstacles:                          # lfc/dds/obstacle_input.hpp
//       source: both                      # array | bodies | both
//       body_timeout_ms: 500              # >= two mocap periods
//       bodies: [{topic, id, shape, radius_m, height_m, detection_radius_m, zone_gain_mps, zone_extent_m}]
//     commands:                           # command::CommandLimits fields
//       max_altitude_m: 3.0
//     security:                           # DDS Security (lfc/dds/security.hpp); absent: unauthenticated
//       enclave: /etc/lfc/enclaves/lfc    # an lfc-keystore enclave folder, checked at load
//       mocap: protected                  # protected | open: mocap and obstacle bodies read by an
//                                         # unauthenticated second participant (docs/dds.md)

#include "lfc/common/config.hpp"
#include "lfc/command/validator.hpp"
#include "lfc/mocap/filter.hpp"
#include "lfc/dds/obstacle_input.hpp"

#include <string>

namespace lfc::dds {

/// Topic names; every one is "rt/..." so ROS 2 sees it as the ROS topic without "rt".
struct TopicNames {
  std::string mocap_pose = "rt/vrpn_mocap/lfc1/pose";  // in: PoseStamped
  std::string obstacles = "rt/lfc/obstacles";          // in: lfc_msgs/ObstacleArray
  std::string command = "rt/lfc/command";              // in: lfc_msgs/Command
  std::string command_ack = "rt/lfc/command_ack";      // out: lfc_msgs/CommandAck
  std::string odom = "rt/lfc/odom";                    // out: nav_msgs/Odometry (vehicle state)
  std::string pose = "rt/lfc/pose";                    // out: PoseStamped (for RViz/Foxglove)
  std::string reference = "rt/lfc/reference";          // out: lfc_msgs/Reference
  std::string setpoint = "rt/lfc/setpoint";            // out: lfc_msgs/PositionSetpoint
  std::string mode = "rt/lfc/mode";                    // out: lfc_msgs/FlightMode
  std::string health = "rt/lfc/health";                // out: lfc_msgs/Health

  /// All names under `prefix` (default "rt/lfc"), mocap topic unchanged.
  static TopicNames with_prefix(const std::string& prefix);
};

struct DdsConfig {
  /// Puts every topic but the mocap one under the fleet vehicle `name` (vehicle_topic_prefix):
  /// what `fleet.name` in `root` (a daemon YAML) does, for lfcd and for lfc-topic --config.
  /// Throws ConfigError naming fleet.name when the name is not valid_vehicle_name, or
  /// dds.topic_prefix when that was set to another prefix than rt/lfc (it would hide the vehicle
  /// from the others).
  void put_under_vehicle(const config::Section& root, const std::string& name);

  int domain_id = 0;
  std::string qos_file;  // absolute path after loading; defaults to the installed profile
  TopicNames topics;
  mocap::MocapConfig mocap;  // dds.mocap (lfc/mocap/filter.hpp)
  command::CommandLimits command_limits;
  ObstacleInputConfig obstacles;  // dds.obstacles: the ObstacleArray and/or obstacle rigid bodies from the mocap
  std::string world_frame_id = "world";  // header.frame_id of published poses
  std::string body_frame_id = "base_link";
  /// dds.security.enclave: the enclave folder (absolute after loading, checked by
  /// load_enclave()); "" = no DDS Security ("DDS unauthenticated" in the start-up line).
  std::string enclave;
  /// dds.security.mocap open: the mocap pose and the obstacle bodies' poses are read through a
  /// second participant without security, so a mocap driver outside the keystore reaches lfcd
  /// (Fast DDS 2.9.1 never matches an unauthenticated writer with a secure participant, even on
  /// a topic its governance leaves open). false (protected): everything on the secure one.
  bool mocap_open = false;

  /// Defaults (domain 0, the source tree's config/qos/lfc_qos.xml).
  static DdsConfig defaults();
  /// Reads a `dds` section; finish() is called on it and its `mocap`, `obstacles` and `commands`
  /// children.
  static DdsConfig from_section(const lfc::config::Section& dds);
};


/// The source tree's profile file (config/qos/lfc_qos.xml).
std::string default_qos_file();

}  // namespace lfc::dds
