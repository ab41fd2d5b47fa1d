#include "us_histogram.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

namespace lfc::bench {
namespace {

TEST(UsHistogram, QuantilesFollowCyclictestBucketRule) {
  // GIVEN 100 samples 0..99 us (as ns with a fraction: floored like cyclictest does)
  UsHistogram h(1000);
  for (int i = 0; i < 100; ++i) h.add_ns(i * 1000 + 999);
  // THEN p50 is the 50th sample's bucket, p99 the 99th, max exact in us
  EXPECT_EQ(h.quantile_us(0.5), 49.0);
  EXPECT_EQ(h.quantile_us(0.99), 98.0);
  EXPECT_EQ(h.quantile_us(0.999), 99.0);
  const Percentiles p = h.summary();
  EXPECT_EQ(p.count, 100U);
  EXPECT_DOUBLE_EQ(p.max_us, 99.999);
  EXPECT_NEAR(p.mean_us, 50.499, 1e-9);
}

TEST(UsHistogram, OverflowsCountAndReportTheMax) {
  UsHistogram h(10);
  for (int i = 0; i < 98; ++i) h.add_us(5);
  h.add_ns(50'000);
  h.add_ns(70'000);
  const Percentiles p = h.summary();
  EXPECT_EQ(p.count, 100U);
  EXPECT_EQ(p.overflows, 2U);
  EXPECT_EQ(p.p50_us, 5.0);
  EXPECT_EQ(p.p99_us, 70.0);  // the 99th sample is above the limit: the max stands in
  EXPECT_EQ(p.max_us, 70.0);
}

TEST(UsHistogram, EmptyIsAllZeroAndNegativeCountsAsZero) {
  UsHistogram h(10);
  EXPECT_EQ(h.summary().count, 0U);
  EXPECT_EQ(h.summary().p99_us, 0.0);
  h.add_ns(-5);
  EXPECT_EQ(h.summary().max_us, 0.0);
  EXPECT_EQ(h.quantile_us(1.0), 0.0);
}

TEST(UsHistogram, MergeAddsAndRejectsOtherLimits) {
  UsHistogram a(100), b(100), c(50);
  a.add_us(10, 3);
  b.add_us(20, 1);
  a.merge(b);
  EXPECT_EQ(a.count(), 4U);
  EXPECT_EQ(a.quantile_us(1.0), 20.0);
  EXPECT_THROW(a.merge(c), std::invalid_argument);
  EXPECT_THROW(UsHistogram bad(0), std::invalid_argument);
}

}  // namespace
}  // namespace lfc::bench
