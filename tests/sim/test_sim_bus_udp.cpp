// lfc::sim::SimBus on the DroneCAN UDP multicast bus (label unit, any kernel; bus 213): the
// simulated vehicle's nodes and a DroneCanNode as lfcd's, each on its own UdpMulticastBus, as
// lfc-sim and lfcd run in the native SIL flights. The node sees the flight controller and the four
// ESCs online and receives ahrs.Solution; its armed setpoint reaches the vehicle, whose motors it
// then drives; a silent node stops transmitting.
#include "lfc/sim/sim_bus.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <string>
#include <thread>

#include "lfc/can/node.hpp"
#include "lfc/can/udp_multicast_bus.hpp"
#include "lfc/common/clock.hpp"
#include "lfc/sim/config.hpp"
#include "source_dir.hpp"

namespace lfc::sim {
namespace {

// The vehicle as lfc-sim builds it from the shipped config/sim.yaml.
VehicleSimConfig vehicle_config() {
  const SimConfig cfg = SimConfig::load(std::string(LFC_SOURCE_DIR) + "/config/sim.yaml");
  VehicleSimConfig c;
  c.vehicle = cfg.scenario.vehicle;
  c.attitude = cfg.scenario.gains.attitude;
  c.start_pos_W_m = cfg.scenario.initial_pos_W_m;
  return c;
}

TEST(SimBusOverUdp, TheDaemonsNodeSeesTheVehicleAndDrivesIt) {
  can::UdpMulticastBus sim_side(213), daemon_side(213);
  CanSimConfig cfg;
  SimBus bus(sim_side, cfg);
  VehicleSim vehicle(vehicle_config());
  can::DroneCanNodeConfig node_cfg;
  node_cfg.node_id = 100;
  can::DroneCanNode node(daemon_side, node_cfg);
  const auto nobody_silent = [](std::uint8_t) { return false; };

  // GIVEN both sides running for 0.3 s (the simulator's 100 Hz I/O tick)
  dronecan::AttitudeSetpoint sp;
  sp.armed = true;
  sp.thrust = 0.5F;
  const std::int64_t t0 = mono_now_ns();
  std::int64_t now = t0;
  for (int tick = 0; tick < 30; ++tick) {
    std::this_thread::sleep_for(std::chrono::nanoseconds(t0 + tick * 10'000'000LL - mono_now_ns()));
    now = mono_now_ns();
    const double t_s = static_cast<double>(now - t0) * 1e-9;
    bus.receive(vehicle, t_s, now);
    vehicle.step(t_s, 0.01);
    bus.transmit(vehicle, now, nobody_silent);
    (void)node.poll(now, 0);
    if (tick >= 20) {
      ASSERT_EQ(node.send_attitude_setpoint(sp), can::IoStatus::ok);
    }
  }
  bus.receive(vehicle, static_cast<double>(now - t0) * 1e-9, now);
  // THEN the daemon's node has every simulated node online and the FC's ahrs.Solution
  EXPECT_TRUE(node.nodes().online(cfg.fc_node_id, now));
  EXPECT_TRUE(node.escs().all_online(4, now));
  EXPECT_GE(node.ahrs_count(), 25U);  // SimBus sends at most one per I/O tick (30 ticks)
  EXPECT_EQ(node.rx_stats().malformed(), 0U);
  // AND its armed setpoints reached the vehicle
  EXPECT_GE(bus.stats().rx_attitude_setpoints, 9U);
  EXPECT_EQ(vehicle.source(), MotorSource::kAttitudeSetpoint);
  EXPECT_EQ(bus.stats().tx_failures, 0U);
  EXPECT_EQ(sim_side.stats().malformed(), 0U);
  EXPECT_GT(sim_side.stats().rx_own, 0U);  // its own frames came back and were skipped
}

TEST(SimBusOverUdp, ASilentNodeStopsTransmitting) {
  can::UdpMulticastBus sim_side(214), daemon_side(214);
  CanSimConfig cfg;
  SimBus bus(sim_side, cfg);
  VehicleSim vehicle(vehicle_config());
  const std::uint8_t fc = cfg.fc_node_id;
  const auto fc_silent = [fc](std::uint8_t node) { return node == fc; };
  const std::int64_t t0 = mono_now_ns();
  for (int tick = 0; tick < 10; ++tick) bus.transmit(vehicle, t0 + tick * 10'000'000LL, fc_silent);
  can::Frame f;
  int from_fc = 0, from_escs = 0;
  while (daemon_side.receive(f, 50) == can::IoStatus::ok) {
    if ((f.id & 0x7F) == fc) ++from_fc;
    if ((f.id & 0x7F) == cfg.esc_node_ids[0]) ++from_escs;
  }
  EXPECT_EQ(from_fc, 0);
  EXPECT_GT(from_escs, 0);
}

}  // namespace
}  // namespace lfc::sim
