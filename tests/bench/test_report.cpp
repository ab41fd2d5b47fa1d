#include "report.hpp"

#include <gtest/gtest.h>

namespace lfc::bench {
namespace {

Results sample_results() {
  Results r;
  r.cpus = 2;
  r.dds_hop.count = 100;
  r.dds_hop.p99_us = 200.0;
  LoopResult l;
  l.name = "pos";
  l.priority = 22;
  l.interval_us = 10000;
  l.wakeup.count = 10;
  l.wakeup.p99_us = 110.0;
  l.cyclictest.count = 10;
  l.cyclictest.p99_us = 100.0;
  r.loops.push_back(l);
  return r;
}

TEST(Report, RatiosAndGoalsWithoutTheDaemon) {
  Results r = sample_results();
  evaluate_goals(r);
  ASSERT_EQ(r.goals.size(), 5U);
  EXPECT_EQ(r.goals[0].name, "e2e_p99_over_dds_p99");
  EXPECT_FALSE(r.goals[0].value.has_value());  // not measured: no pass/fail
  EXPECT_FALSE(r.goals[0].pass.has_value());
  EXPECT_EQ(r.goals[1].name, "wakeup_p99_over_cyclictest_p99.pos");
  EXPECT_NEAR(*r.goals[1].value, 1.1, 1e-12);
  EXPECT_TRUE(*r.goals[1].pass);
}

TEST(Report, E2eRatioAndFailingGoal) {
  Results r = sample_results();
  Percentiles e;
  e.count = 50;
  e.p99_us = 300.0;
  r.e2e = e;
  r.daemon_cpu_percent = 7.0;
  evaluate_goals(r);
  EXPECT_DOUBLE_EQ(*e2e_ratio(r), 1.5);
  EXPECT_FALSE(*r.goals[0].pass);
  EXPECT_FALSE(*r.goals[2].pass);  // CPU 7 % > 5 %
}

TEST(Report, JsonHasNullForUnmeasuredAndEscapesText) {
  Results r = sample_results();
  r.daemon_note = "no \"vcan\"";
  evaluate_goals(r);
  const std::string js = format_json(r);
  EXPECT_NE(js.find("\"e2e\": null"), std::string::npos);
  EXPECT_NE(js.find("\"e2e_p99_over_dds_p99\": null"), std::string::npos);
  EXPECT_NE(js.find("\"pos\": 1.1"), std::string::npos);
  EXPECT_NE(js.find("\"note\": \"no \\\"vcan\\\"\""), std::string::npos);
}

}  // namespace
}  // namespace lfc::bench
