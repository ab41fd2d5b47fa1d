// judge_bus: how the reference generator reads the CAN interface's BusHealth report.
#include "lfc/lfcd/bus_freshness.hpp"

#include <gtest/gtest.h>

namespace lfc::lfcd {
namespace {

constexpr std::int64_t kMs = 1'000'000;

BusHealth healthy_report(std::int64_t stamp_ns, std::int64_t ahrs_ns) {
  BusHealth b;
  b.attitude_online = true;
  b.escs_online = true;
  b.escs_healthy = true;
  b.stamp_ns = stamp_ns;
  b.ahrs_stamp_ns = ahrs_ns;
  return b;
}

TEST(BusFreshness, FreshReportIsBelieved) {
  const BusView v = judge_bus(healthy_report(1000 * kMs, 990 * kMs), 1010 * kMs, 100.0);
  EXPECT_TRUE(v.attitude_online);
  EXPECT_TRUE(v.escs_online);
  EXPECT_TRUE(v.escs_healthy);
}

// The false "attitude controller offline" of the SIL flights: one CAN cycle (preempted on the
// one-CPU guest) took 675 ms, so its report, stamped at the cycle start, was 600+ ms old when
// read, while the ahrs.Solution it carried was within the configured 1500 ms timeout.
TEST(BusFreshness, SlowCanCycleWithinTheAhrsTimeoutKeepsTheControllerOnline) {
  const BusView v = judge_bus(healthy_report(1000 * kMs, 995 * kMs), 1675 * kMs, 1500.0);
  EXPECT_TRUE(v.attitude_online);
  EXPECT_TRUE(v.escs_online);
}

TEST(BusFreshness, AhrsOlderThanItsTimeoutAtTheReadersClockIsOffline) {
  // The CAN cycle judged it fresh (attitude_online), but by the reader's now it is 150 ms old.
  const BusView v = judge_bus(healthy_report(1000 * kMs, 950 * kMs), 1100 * kMs, 100.0);
  EXPECT_FALSE(v.attitude_online);
  EXPECT_TRUE(v.escs_online);  // the ESC figures are still a fresh report
}

TEST(BusFreshness, ShippedTimeoutKeepsTheHalfSecondReportLimit) {
  const BusView v = judge_bus(healthy_report(1000 * kMs, 1000 * kMs), 1501 * kMs, 100.0);
  EXPECT_FALSE(v.attitude_online);
  EXPECT_FALSE(v.escs_online);
  EXPECT_FALSE(v.escs_healthy);
}

TEST(BusFreshness, ReportOlderThanTheLongAhrsTimeoutVouchesForNothing) {
  const BusView v = judge_bus(healthy_report(1000 * kMs, 1000 * kMs), 2600 * kMs, 1500.0);
  EXPECT_FALSE(v.attitude_online);
  EXPECT_FALSE(v.escs_online);
}

TEST(BusFreshness, NoReportOrNoAhrsYetIsOffline) {
  EXPECT_FALSE(judge_bus(BusHealth{}, 1000 * kMs, 100.0).attitude_online);
  EXPECT_FALSE(judge_bus(BusHealth{}, 1000 * kMs, 100.0).escs_online);
  EXPECT_FALSE(judge_bus(healthy_report(1000 * kMs, 0), 1000 * kMs, 100.0).attitude_online);
}

TEST(BusFreshness, ReporterSaysOfflineStaysOffline) {
  BusHealth b = healthy_report(1000 * kMs, 1000 * kMs);
  b.attitude_online = false;  // e.g. the FC reports critical health
  EXPECT_FALSE(judge_bus(b, 1001 * kMs, 100.0).attitude_online);
}

TEST(BusFreshness, FlightControllerNodeIsOnlineByItsNodeStatusAndHealth) {
  BusHealth b = healthy_report(1000 * kMs, 800 * kMs);  // ahrs 200 ms old: late
  b.fc_node_online = true;
  b.fc_health = 2;  // ERROR: alive
  const BusView late = judge_bus(b, 1001 * kMs, 100.0);
  EXPECT_FALSE(late.attitude_online);
  EXPECT_TRUE(late.fc_node_online) << "a late ahrs.Solution alone does not make the node offline";
  b.fc_health = 3;  // CRITICAL
  EXPECT_FALSE(judge_bus(b, 1001 * kMs, 100.0).fc_node_online);
  b.fc_health = 0;
  b.fc_node_online = false;
  EXPECT_FALSE(judge_bus(b, 1001 * kMs, 100.0).fc_node_online);
  b.fc_node_online = true;
  EXPECT_FALSE(judge_bus(b, 1000 * kMs + kBusReportStale_ns, 100.0).fc_node_online) << "a stale report vouches for nothing";
}

}  // namespace
}  // namespace lfc::lfcd
