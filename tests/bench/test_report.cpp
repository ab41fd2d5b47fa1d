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

/// sample_results() with stage B's e2e p99 at `p99_us` (the DDS hop's is 200 us).
Results with_e2e_p99(double p99_us) {
  Results r = sample_results();
  Percentiles e;
  e.count = 50;
  e.p99_us = p99_us;
  r.e2e = e;
  return r;
}

TEST(Report, RatiosAndGoalsWithoutTheDaemon) {
  Results r = sample_results();
  evaluate_goals(r);
  ASSERT_EQ(r.goals.size(), 7U);
  EXPECT_EQ(r.goals[0].name, "e2e_p99_over_dds_p99");
  EXPECT_FALSE(r.goals[0].value.has_value());  // not measured: no pass/fail
  EXPECT_FALSE(r.goals[0].pass.has_value());
  EXPECT_EQ(r.goals[1].name, "wakeup_p99_over_cyclictest_p99.pos");
  EXPECT_NEAR(*r.goals[1].value, 1.1, 1e-12);
  EXPECT_TRUE(*r.goals[1].pass);
}

TEST(Report, E2eRatioAndFailingGoal) {
  Results r = with_e2e_p99(300.0);
  r.daemon_cpu_percent = 4.0;
  evaluate_goals(r);
  EXPECT_DOUBLE_EQ(*e2e_ratio(r), 1.5);
  EXPECT_FALSE(*r.goals[0].pass);
  EXPECT_FALSE(*r.goals[2].pass);  // CPU 4 % > 3 %
}

TEST(Report, TheE2eGoalIsTighterWithoutLoad) {
  // GIVEN e2e p99 1.2 x the DDS hop's
  Results r = with_e2e_p99(240.0);
  // THEN it misses the quiet goal (1.10) and meets the loaded one (1.25)
  evaluate_goals(r);
  EXPECT_EQ(r.goals[0].limit, "<= 1.10");
  EXPECT_FALSE(*r.goals[0].pass);
  r.load = true;
  evaluate_goals(r);
  EXPECT_EQ(r.goals[0].limit, "<= 1.25");
  EXPECT_TRUE(*r.goals[0].pass);
}

TEST(Report, ChainGoalsJudgeLfcdsOwnInterval) {
  Results r = sample_results();
  evaluate_goals(r);
  EXPECT_FALSE(r.goals[5].pass.has_value());  // stage B not run: not measured
  Percentiles c;
  c.count = 6000;
  c.p50_us = 25.0;
  c.p99_us = 140.0;
  r.chain = c;
  evaluate_goals(r);
  EXPECT_EQ(r.goals[5].name, "chain_dds_receive_to_can_write_p50_us");
  EXPECT_TRUE(*r.goals[5].pass);
  EXPECT_EQ(r.goals[6].name, "chain_dds_receive_to_can_write_p99_us");
  EXPECT_FALSE(*r.goals[6].pass);
  EXPECT_NE(format_json(r).find("\"chain_dds_receive_to_can_write\": {"), std::string::npos);
}

TEST(Report, P999OnlyWithTenSamplesBeyondItAndFewSamplesAreMarked) {
  Results r = sample_results();
  r.dds_hop.count = 5000;  // 5 samples beyond p99.9: not a figure; and fewer than 6000
  r.dds_hop.p999_us = 777.0;
  LoopResult& l = r.loops[0];
  l.wakeup.count = 10000;  // exactly 10 beyond it
  l.wakeup.p999_us = 555.0;
  l.cyclictest.count = kSamplesWanted;  // enough for p99, not for p99.9
  l.cyclictest.p999_us = 333.0;
  evaluate_goals(r);
  const std::string table = format_table(r);
  const auto line_of = [&](const std::string& start) {
    const std::size_t at = table.find(start);
    return at == std::string::npos ? std::string() : table.substr(at, table.find('\n', at) - at);
  };
  const std::string hop = line_of("dds_hop");
  EXPECT_EQ(hop.find("777"), std::string::npos) << hop;
  EXPECT_NE(hop.find(" - "), std::string::npos) << hop;
  EXPECT_NE(hop.find("(few)"), std::string::npos) << hop;
  const std::string wake = line_of("wakeup pos");
  EXPECT_NE(wake.find("555"), std::string::npos) << wake;
  EXPECT_EQ(wake.find("(few)"), std::string::npos) << wake;
  const std::string cyc = line_of("cyclictest pos");
  EXPECT_EQ(cyc.find("(few)"), std::string::npos) << cyc;
  EXPECT_EQ(cyc.find("333"), std::string::npos) << cyc;
  const std::string js = format_json(r);
  EXPECT_EQ(js.find("777"), std::string::npos) << "p99.9 of 5000 samples is null in the JSON";
  EXPECT_EQ(js.find("333"), std::string::npos) << "p99.9 of 6000 samples too";
  EXPECT_NE(js.find("555"), std::string::npos);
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
