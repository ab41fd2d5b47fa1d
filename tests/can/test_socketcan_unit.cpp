// Pure parts of lfc::can that need no CAN interface: error frames to bus state, output modes,
// filters for the node.
#include <gtest/gtest.h>

#include <linux/can/error.h>

#include <stdexcept>
#include <string>

#include "lfc/can/node.hpp"
#include "lfc/can/socketcan.hpp"

namespace {

using lfc::can::BusState;

BusState after(BusState now, std::uint32_t cls, std::uint8_t ctrl, bool& restarted) {
  const std::uint8_t data[8] = {0, ctrl, 0, 0, 0, 0, 0, 0};
  return lfc::can::bus_state_after_error_frame(now, cls, data, restarted);
}

TEST(BusState, ControllerWarningPassiveBusOffAndRestart) {
  bool r = false;
  EXPECT_EQ(after(BusState::error_active, CAN_ERR_CRTL, CAN_ERR_CRTL_RX_WARNING, r), BusState::error_warning);
  EXPECT_EQ(after(BusState::error_active, CAN_ERR_CRTL, CAN_ERR_CRTL_TX_WARNING, r), BusState::error_warning);
  EXPECT_EQ(after(BusState::error_warning, CAN_ERR_CRTL, CAN_ERR_CRTL_RX_PASSIVE, r), BusState::error_passive);
  EXPECT_EQ(after(BusState::error_passive, CAN_ERR_BUSOFF, 0, r), BusState::bus_off);
  EXPECT_FALSE(r);
  EXPECT_EQ(after(BusState::bus_off, CAN_ERR_RESTARTED, 0, r), BusState::error_active);
  EXPECT_TRUE(r);
  EXPECT_EQ(after(BusState::error_passive, CAN_ERR_CRTL, CAN_ERR_CRTL_ACTIVE, r), BusState::error_active);
  // Overflow-only controller reports and other classes leave the state alone.
  EXPECT_EQ(after(BusState::error_warning, CAN_ERR_CRTL, CAN_ERR_CRTL_RX_OVERFLOW, r), BusState::error_warning);
  EXPECT_EQ(after(BusState::bus_off, CAN_ERR_ACK, 0, r), BusState::bus_off);
}

TEST(OutputMode, ParsesTheTwoModesAndNamesTheChoices) {
  EXPECT_EQ(lfc::can::parse_output_mode("attitude"), lfc::can::OutputMode::attitude);
  EXPECT_EQ(lfc::can::parse_output_mode("motors"), lfc::can::OutputMode::motors);
  try {
    (void)lfc::can::parse_output_mode("servo");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "CAN output mode 'servo' is not one of: attitude, motors");
  }
}

TEST(NodeFilters, MatchOnlyTheConsumedMessageTypes) {
  const auto filters = lfc::can::dronecan_node_filters();
  auto passes = [&](std::uint32_t id) {
    for (const auto& f : filters) {
      if ((id & f.mask) == (f.id & f.mask)) return true;
    }
    return false;
  };
  EXPECT_TRUE(passes(0x1001550A));                       // NodeStatus from 10
  EXPECT_TRUE(passes(lfc::dronecan::message_can_id(24, 1034, 20)));  // esc.Status
  EXPECT_TRUE(passes(lfc::dronecan::message_can_id(8, 1000, 9)));    // ahrs.Solution
  EXPECT_FALSE(passes(0x0004060A));                      // RawCommand
  EXPECT_FALSE(passes(lfc::dronecan::service_can_id(16, 0x55, true, 10, 20)));
}

}  // namespace
