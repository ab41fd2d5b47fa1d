#include "cyclictest.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace lfc::bench {
namespace {

const std::string kData = LFC_BENCH_TEST_DATA;

std::string error_of(const std::string& path) {
  UsHistogram h(100);
  try {
    parse_cyclictest_us_histogram(path, h);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(Cyclictest, ParsesBucketsOverflowsAndExactMax) {
  UsHistogram h(100);
  parse_cyclictest_us_histogram(kData + "/cyclictest.hist", h);
  const Percentiles p = h.summary();
  EXPECT_EQ(p.count, 10U);  // 9 in buckets + 1 overflow
  EXPECT_EQ(p.overflows, 1U);
  EXPECT_EQ(p.p50_us, 3.0);
  EXPECT_EQ(p.p99_us, 950.0);
  EXPECT_EQ(p.max_us, 950.0);
}

TEST(Cyclictest, MalformedLineIsNamed) {
  EXPECT_EQ(error_of(kData + "/bad.hist"), "cyclictest histogram " + kData + "/bad.hist:3: '000001 garbage' is not 'US COUNT'");
}

TEST(Cyclictest, MissingFileIsNamed) {
  EXPECT_EQ(error_of(kData + "/none.hist"), "cyclictest histogram " + kData + "/none.hist: cannot open (did cyclictest run?)");
}

TEST(Cyclictest, CommandLineCarriesPriorityIntervalLoopsAndLimit) {
  const auto argv = cyclictest_argv({26, 10000, 100, 20000, "/tmp/h"});
  const std::string joined = [&] {
    std::string s;
    for (const auto& a : argv) s += a + " ";
    return s;
  }();
  EXPECT_EQ(joined, "cyclictest -q -m --default-system -t 1 -p 26 -i 10000 -l 100 -h 20000 --histfile /tmp/h ");
}

}  // namespace
}  // namespace lfc::bench
