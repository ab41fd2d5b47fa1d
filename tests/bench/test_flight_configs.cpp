// The flying stage B's derived configurations (src/bench/flight.hpp).
#include "flight.hpp"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

namespace lfc::bench {
namespace {

const std::string kMission = std::string(LFC_TEST_CONFIG_DIR) + "/sim-scenarios/experiment_arc.yaml";

class FlightConfigsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string tmpl = (std::filesystem::temp_directory_path() / "lfc-flight-configs-XXXXXX").string();
    ASSERT_NE(::mkdtemp(tmpl.data()), nullptr);
    dir_ = tmpl;
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& text) {
    const std::string path = dir_ + "/" + name;
    std::ofstream(path) << text;
    return path;
  }
  std::string dir_;
};

TEST_F(FlightConfigsTest, TheVehicleGetsTheDaemonsBusAndDdsAndTheMissionLastsTheRun) {
  // GIVEN a daemon on mcast:40, domain 7, and a vehicle config of its own on vcan0, domain 0
  const std::string lfcd = write("in_lfcd.yaml", "mission: " + kMission +
                                                     "\ndds:\n  domain_id: 7\n  topics:\n    command: rt/x/command\n"
                                                     "can:\n  interface: mcast:40\n  mcast_interface: 127.0.0.1\n"
                                                     "logging:\n  folder: /var/log/lfc\n");
  const std::string sim = write("in_sim.yaml",
                                "scenario: other\ncan:\n  interface: vcan0\n  fc_node_id: 10\n"
                                "mocap:\n  latency_ms: 5\n  rate_hz: 100\n"
                                "dds:\n  domain_id: 0\n  security:\n    enclave: /ks/veh\n");
  // WHEN the flying stage's files are derived for a 250.4 s run
  const FlightConfigs c = write_flight_configs({lfcd, sim, dir_, 250.4});
  const YAML::Node l = YAML::LoadFile(c.lfcd_yaml);
  const YAML::Node s = YAML::LoadFile(c.sim_yaml);
  // THEN lfcd's mission lasts the run and its flight log stays in the run's folder
  EXPECT_EQ(c.mission, kMission);
  EXPECT_EQ(c.command_topic, "rt/x/command");
  EXPECT_DOUBLE_EQ(l["mission_duration_s"].as<double>(), 251.0);
  EXPECT_EQ(l["logging"]["folder"].as<std::string>(), dir_ + "/flight_logs");
  EXPECT_EQ(l["mission"].as<std::string>(), kMission);
  // AND the vehicle flies lfcd's mission on lfcd's bus and DDS, keeping its own security and nodes
  EXPECT_EQ(s["scenario"].as<std::string>(), kMission);
  EXPECT_EQ(s["dds"]["domain_id"].as<int>(), 7);
  EXPECT_EQ(s["dds"]["topics"]["command"].as<std::string>(), "rt/x/command");
  EXPECT_EQ(s["dds"]["security"]["enclave"].as<std::string>(), "/ks/veh");
  EXPECT_EQ(s["can"]["interface"].as<std::string>(), "mcast:40");
  EXPECT_EQ(s["can"]["mcast_interface"].as<std::string>(), "127.0.0.1");
  EXPECT_EQ(s["can"]["fc_node_id"].as<int>(), 10);
  // AND a pose's header stamp is its send instant
  EXPECT_DOUBLE_EQ(s["mocap"]["latency_ms"].as<double>(), 0.0);
  EXPECT_DOUBLE_EQ(s["mocap"]["rate_hz"].as<double>(), 100.0);
}

TEST_F(FlightConfigsTest, ADaemonConfigWithoutABusIsRefusedNamingFileAndKey) {
  const std::string lfcd = write("in_lfcd.yaml", "mission: " + kMission + "\ndds:\n  domain_id: 7\n");
  const std::string sim = write("in_sim.yaml", "can:\n  interface: vcan0\n");
  try {
    (void)write_flight_configs({lfcd, sim, dir_, 10.0});
    FAIL() << "a daemon config without can: was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(lfcd + ": can"), std::string::npos) << e.what();
  }
}

TEST_F(FlightConfigsTest, AnUnknownMissionIsRefusedNamingIt) {
  const std::string lfcd = write("in_lfcd.yaml", "mission: no_such_mission\ndds: {}\ncan:\n  interface: vcan0\n");
  const std::string sim = write("in_sim.yaml", "can:\n  interface: vcan0\n");
  try {
    (void)write_flight_configs({lfcd, sim, dir_, 10.0});
    FAIL() << "an unknown mission was accepted";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_mission"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace lfc::bench
