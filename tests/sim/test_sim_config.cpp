// lfc-sim configuration and fault commands: every bad input names what, where and why.
#include "lfc/sim/config.hpp"
#include "source_dir.hpp"

#include <gtest/gtest.h>

#include "../common/key_table.hpp"

#include <string>

namespace lfc::sim {
namespace {

std::string config_error(const std::string& yaml) {
  try {
    SimConfig::from_section(config::Section::load_string(yaml, "sim.yaml"));
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "no error";
}

const std::string kScenario = "scenario: experiment_arc\n";

TEST(SimConfig, LoadsTheShippedFile) {
  const SimConfig c = SimConfig::load(std::string(LFC_SOURCE_DIR) + "/config/sim.yaml");
  EXPECT_EQ(c.scenario.vehicle.name, "quad_249g");
  EXPECT_EQ(c.scenario.obstacles.size(), 1u);
  EXPECT_DOUBLE_EQ(c.mocap.rate_hz, 100.0);
  EXPECT_DOUBLE_EQ(c.can.esc_timeout_ms, 200.0);
}

TEST(SimConfig, CanInterfaceMayBeAUdpMulticastBus) {
  const SimConfig d = SimConfig::load(std::string(LFC_SOURCE_DIR) + "/config/sim.yaml");
  EXPECT_EQ(d.can.interface, "vcan0");
  EXPECT_EQ(d.can.mcast.interface_address, "127.0.0.1");
  EXPECT_EQ(d.can.mcast.ttl, 0);
  const SimConfig c = SimConfig::from_section(
      config::Section::load_string(kScenario + "can: {interface: 'mcast:3', mcast_ttl: 1}\n", "sim.yaml"));
  EXPECT_EQ(c.can.interface, "mcast:3");
  EXPECT_EQ(c.can.mcast.ttl, 1);
  EXPECT_EQ(config_error(kScenario + "can: {interface: 'mcast:999'}\n"),
            "sim.yaml:2: can.interface: CAN interface 'mcast:999': '999' is not a DroneCAN UDP bus number 0..255 "
            "(mcast:B is multicast group 239.65.82.B)");
  EXPECT_EQ(config_error(kScenario + "can: {mcast_interface: 127.0.0}\n"),
            "sim.yaml:2: can.mcast_interface: multicast interface address '127.0.0' is not a dotted IPv4 address "
            "(e.g. 127.0.0.1)");
  EXPECT_EQ(config_error(kScenario + "can: {mcast_ttl: -1}\n"), "sim.yaml:2: can.mcast_ttl: -1 is out of range [0, 255]");
}

TEST(SimConfig, Errors) {
  EXPECT_EQ(config_error(kScenario + "physics_rate_hz: 50\n"), "sim.yaml:2: physics_rate_hz: 50 is out of range [100, 2000]");
  EXPECT_EQ(config_error(kScenario + "mocap: {rate_hz: 100, latncy_ms: 3}\n"), "sim.yaml:2: mocap.latncy_ms: unknown key");
  EXPECT_EQ(config_error(kScenario + "faults: [{kind: meteor}]\n"),
            "sim.yaml:2: faults[0].kind: 'meteor' is not one of: mocap_dropout, mocap_latency, mocap_nan, mocap_jump, "
            "silent_node, failed_esc, ahrs_pause, mocap_rate, mocap_jitter, esc_errors");
  EXPECT_EQ(config_error(kScenario + "faults: [{kind: failed_esc, esc_index: 4}]\n"),
            "sim.yaml:2: faults[0].esc_index: 4 is out of range [0, 3]");
  EXPECT_EQ(config_error("physics_rate_hz: 400\n"), "sim.yaml:1: scenario: required key is missing");
  EXPECT_EQ(config_error(kScenario + "can: {setpoint_timeout_ms: 300, offboard_loss_ms: 200}\n"),
            "sim.yaml:2: can.offboard_loss_ms: must be >= setpoint_timeout_ms (300.000000)");
  EXPECT_EQ(config_error(kScenario + "faults: [{kind: mocap_rate, rate_hz: 0}]\n"),
            "sim.yaml:2: faults[0].rate_hz: 0 is out of range [1, 1000]");
}

TEST(SimConfig, EveryNumberKeyIsReadIntoItsMember) {
  const test::KeyValues root = {{"ground_z_m", 0.5},        {"physics_rate_hz", 500},  {"io_rate_hz", 250},
                                {"obstacles_rate_hz", 20},  {"trajectory_rate_hz", 40}};
  const test::KeyValues mocap = {{"rate_hz", 120},        {"latency_ms", 7},           {"noise_pos_m", 0.001},
                                 {"noise_rot_rad", 0.002}, {"dropout_probability", 0.1}, {"seed", 3e9}};
  const test::KeyValues can = {{"ahrs_rate_hz", 250},        {"esc_status_rate_hz", 20}, {"esc_timeout_ms", 300},
                               {"setpoint_timeout_ms", 250}, {"offboard_loss_ms", 1500}, {"failsafe_descent_mps", 0.4}};
  const SimConfig c = SimConfig::from_section(config::Section::load_string(
      kScenario + test::yaml_lines(root) + "mocap: " + test::yaml_flow(mocap) + "\ncan: " + test::yaml_flow(can) + "\n",
      "sim.yaml"));
  test::expect_members(c, SimConfig::number_keys(), root);
  test::expect_members(c.mocap, MocapSimConfig::number_keys(), mocap);
  test::expect_members(c.mocap, MocapSimConfig::integer_keys(), mocap);
  test::expect_members(c.can, CanSimConfig::number_keys(), can);
}

TEST(SimConfig, LoadingRefusesEachTableKeyOutsideItsRange) {
  const auto in = [](const std::string& section) {
    return [section](const std::string& k, const std::string& v) {
      const std::string line = section.empty() ? k + ": " + v : section + ": {" + k + ": " + v + "}";
      (void)SimConfig::from_section(config::Section::load_string(kScenario + line + "\n", "sim.yaml"));
    };
  };
  test::expect_loading_refuses_each_key(SimConfig::number_keys(), in(""));
  test::expect_loading_refuses_each_key(MocapSimConfig::number_keys(), in("mocap"), "mocap.");
  test::expect_loading_refuses_each_key(MocapSimConfig::integer_keys(), in("mocap"), "mocap.");
  test::expect_loading_refuses_each_key(CanSimConfig::number_keys(), in("can"), "can.");
}

TEST(SimConfig, ObstaclesAsBodiesAndTheirClock) {
  const std::string body =
      "dds:\n  obstacles:\n    source: bodies\n    bodies:\n"
      "      - {topic: rt/vrpn_mocap/obstacle1/pose, id: ID, shape: cylinder, radius_m: 0.35, height_m: 2.4,\n"
      "         detection_radius_m: 0.75, zone_gain_mps: [6, 6, 0], zone_extent_m: [0.18, 0.18, 0.18]}\n";
  std::string one = body;
  one.replace(one.find("ID"), 2, "1");
  const SimConfig c = SimConfig::from_section(
      config::Section::load_string(kScenario + "obstacles_clock: command\n" + one, "sim.yaml"));
  EXPECT_EQ(c.obstacles_clock, ObstacleClock::kCommand);
  EXPECT_EQ(c.dds.obstacles.source, dds::ObstacleSource::Bodies);
  ASSERT_EQ(c.dds.obstacles.bodies.size(), 1u);
  EXPECT_FALSE(c.dds.obstacles.reads_array()) << "what lfcd would read is what lfc-sim publishes";
  EXPECT_TRUE(c.dds.obstacles.reads_bodies());
  EXPECT_EQ(SimConfig::from_section(config::Section::load_string(kScenario, "sim.yaml")).obstacles_clock,
            ObstacleClock::kStart);
  std::string two = body;
  two.replace(two.find("ID"), 2, "2");
  EXPECT_EQ(config_error(kScenario + two),
            "sim.yaml:6: dds.obstacles.bodies[0].id: 2 names no obstacle of scenario experiment_arc (its 1 "
            "obstacle(s) are ids 1..1, in file order)");
  EXPECT_EQ(config_error(kScenario + "obstacles_clock: later\n"),
            "sim.yaml:2: obstacles_clock: 'later' is not one of: start, command");
}

TEST(SimConfig, ScheduledFault) {
  const SimConfig c = SimConfig::from_section(config::Section::load_string(
      kScenario + "faults: [{kind: mocap_dropout, start_s: 10, duration_s: 2, from: takeoff}]\n", "sim.yaml"));
  ASSERT_EQ(c.faults.size(), 1u);
  EXPECT_EQ(c.faults[0].kind, FaultKind::kMocapDropout);
  EXPECT_TRUE(c.faults[0].from_takeoff);
  EXPECT_DOUBLE_EQ(c.faults[0].duration_s, 2.0);
}

// Every key of a faults entry, each with the kind that takes it.
TEST(SimConfig, EveryFaultKeyIsReadIntoItsMember) {
  const auto fault = [](const std::string& entry) {
    return fault_from_section(config::Section::load_string(entry, "f.yaml"));
  };
  const Fault d = fault("{kind: mocap_dropout, start_s: 3, duration_s: 4}");
  EXPECT_DOUBLE_EQ(d.start_s, 3.0);
  EXPECT_DOUBLE_EQ(d.duration_s, 4.0);
  EXPECT_DOUBLE_EQ(fault("{kind: mocap_latency, latency_ms: 40}").latency_ms, 40.0);
  EXPECT_DOUBLE_EQ(fault("{kind: mocap_jump, jump_m: -2}").jump_m, -2.0);
  EXPECT_DOUBLE_EQ(fault("{kind: mocap_rate, rate_hz: 30}").rate_hz, 30.0);
  EXPECT_DOUBLE_EQ(fault("{kind: mocap_jitter, jitter_ms: 12}").jitter_ms, 12.0);
  EXPECT_EQ(fault("{kind: silent_node, node_id: 21}").node_id, 21);
  EXPECT_EQ(fault("{kind: failed_esc, esc_index: 2}").esc_index, 2);
  EXPECT_EQ(fault("{kind: esc_errors, esc_index: 3}").esc_index, 3);
  // A kind reads its own argument only, and needs it.
  EXPECT_EQ(test::what_of([&] { (void)fault("{kind: mocap_rate, rate_hz: 30, latency_ms: 5}"); }),
            "f.yaml:1: latency_ms: unknown key");
  EXPECT_EQ(test::what_of([&] { (void)fault("{kind: silent_node}"); }), "f.yaml:1: node_id: required key is missing");
}

// The file and the command line check a fault's argument against the same range.
TEST(SimConfig, FaultFileAndCommandLineRefuseEachKeyOutsideItsRange) {
  const auto kind_of = [](const std::string& key) -> std::string {
    if (key == "node_id") return "silent_node";
    if (key == "esc_index") return "failed_esc";
    if (key == "latency_ms") return "mocap_latency";
    if (key == "jump_m") return "mocap_jump";
    if (key == "rate_hz") return "mocap_rate";
    if (key == "jitter_ms") return "mocap_jitter";
    return "mocap_dropout";
  };
  const auto load = [&](const std::string& k, const std::string& v) {
    (void)fault_from_section(config::Section::load_string("{kind: " + kind_of(k) + ", " + k + ": " + v + "}", "f.yaml"));
  };
  test::expect_loading_refuses_each_key(Fault::number_keys(), load);
  test::expect_loading_refuses_each_key(Fault::argument_keys(), load);
  test::expect_loading_refuses_each_key(Fault::integer_argument_keys(), load);
  Fault f;
  EXPECT_EQ(fault_from_command("mocap_jump 101", f), "mocap_jump: jump must be -100..100 m");
  EXPECT_EQ(fault_from_command("mocap_latency 2001", f), "mocap_latency: latency must be 0..2000 ms");
}

TEST(SimFaultCommand, ParsesEveryKind) {
  Fault f;
  EXPECT_EQ(fault_from_command("mocap_dropout 3", f), "");
  EXPECT_EQ(f.kind, FaultKind::kMocapDropout);
  EXPECT_DOUBLE_EQ(f.duration_s, 3.0);
  EXPECT_EQ(fault_from_command("silent_node 21", f), "");
  EXPECT_EQ(f.node_id, 21);
  EXPECT_DOUBLE_EQ(f.duration_s, 0.0);
  EXPECT_EQ(fault_from_command("failed_esc 2 1.5", f), "");
  EXPECT_EQ(f.esc_index, 2);
  EXPECT_EQ(fault_from_command("mocap_latency 50", f), "");
  EXPECT_DOUBLE_EQ(f.latency_ms, 50.0);
  EXPECT_EQ(fault_from_command("mocap_jump 0.5 0.1", f), "");
  EXPECT_DOUBLE_EQ(f.jump_m, 0.5);
  EXPECT_EQ(fault_from_command("ahrs_pause 0.15", f), "");
  EXPECT_EQ(f.kind, FaultKind::kAhrsPause);
  EXPECT_DOUBLE_EQ(f.duration_s, 0.15);
  EXPECT_EQ(fault_from_command("mocap_rate 50 8", f), "");
  EXPECT_EQ(f.kind, FaultKind::kMocapRate);
  EXPECT_DOUBLE_EQ(f.rate_hz, 50.0);
  EXPECT_DOUBLE_EQ(f.duration_s, 8.0);
  EXPECT_EQ(fault_from_command("mocap_jitter 30", f), "");
  EXPECT_DOUBLE_EQ(f.jitter_ms, 30.0);
  EXPECT_EQ(fault_from_command("esc_errors 3", f), "");
  EXPECT_EQ(f.kind, FaultKind::kEscErrors);
  EXPECT_EQ(f.esc_index, 3);
}

TEST(SimFaultCommand, RejectsBadCommands) {
  Fault f;
  EXPECT_EQ(fault_from_command("explode", f), "unknown fault 'explode'");
  EXPECT_EQ(fault_from_command("silent_node", f), "silent_node: missing argument");
  EXPECT_EQ(fault_from_command("silent_node 200", f), "silent_node: node ID must be 1..127");
  EXPECT_EQ(fault_from_command("failed_esc 7", f), "failed_esc: ESC index must be 0..3");
  EXPECT_EQ(fault_from_command("esc_errors 4", f), "esc_errors: ESC index must be 0..3");
  EXPECT_EQ(fault_from_command("esc_errors", f), "esc_errors: missing argument");
  EXPECT_EQ(fault_from_command("mocap_dropout 1 extra", f), "mocap_dropout: unexpected 'extra'");
  EXPECT_EQ(fault_from_command("mocap_dropout -1", f), "mocap_dropout: duration must be >= 0");
  EXPECT_EQ(fault_from_command("mocap_rate", f), "mocap_rate: missing argument");
  EXPECT_EQ(fault_from_command("mocap_rate 0", f), "mocap_rate: rate must be 1..1000 Hz");
  EXPECT_EQ(fault_from_command("mocap_jitter -5", f), "mocap_jitter: jitter must be 0..2000 ms");
}

}  // namespace
}  // namespace lfc::sim
