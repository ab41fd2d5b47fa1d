#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <stdexcept>
#include <memory>
#include <thread>
#include <vector>

#include "lfc/rt/deadline_monitor.hpp"
#include "lfc/rt/histogram.hpp"
#include "lfc/rt/monitor_board.hpp"
#include "stress_scale.hpp"

using lfc::rt::CycleSample;
using lfc::rt::FakeClock;
using lfc::rt::Fault;
using lfc::rt::LatencyHistogram;
using lfc::rt::MonitorConfig;
using lfc::rt::ThreadMonitor;
using lfc::rt::kNoInput;

namespace {

constexpr std::int64_t kMs = 1'000'000;

// A fixture with a run helper: cycle k is released at k ms and takes `response_ns` from release
// to end; it wakes 20 us late and uses an input stamped `input_age_ns` before waking.
class MonitorTest : public ::testing::Test {
 protected:
  MonitorConfig config() {
    MonitorConfig c;
    c.name = "pos";
    c.period_ns = kMs;
    c.deadline_ns = 800'000;
    c.miss_fault_after = 3;
    c.miss_clear_after = 2;
    c.input_max_age_ns = 5 * kMs;
    return c;
  }
  void run_cycle(ThreadMonitor& m, std::int64_t response_ns, std::int64_t input_age_ns = 1 * kMs) {
    CycleSample s;
    s.planned_ns = next_release_;
    s.woke_ns = next_release_ + 20'000;
    s.end_ns = next_release_ + response_ns;
    s.input_stamp_ns = input_age_ns == kNoInput ? kNoInput : s.woke_ns - input_age_ns;
    const std::int64_t late = s.end_ns - s.planned_ns;
    s.skipped_periods = late >= kMs ? static_cast<std::uint64_t>(late / kMs) : 0;
    m.record(s);
    next_release_ += static_cast<std::int64_t>(s.skipped_periods + 1) * kMs;
    clock_.set_ns(s.end_ns);
  }
  FakeClock clock_{0};
  std::int64_t next_release_ = 10 * kMs;
};

double rel_error(std::int64_t got, double want) { return std::abs(static_cast<double>(got) - want) / want; }

}  // namespace

TEST(LatencyHistogram, BucketsTileTheRangeWithoutGaps) {
  for (std::size_t i = 0; i + 1 < LatencyHistogram::kBuckets; ++i) {
    const std::uint64_t upper = LatencyHistogram::bucket_upper(i);
    ASSERT_EQ(LatencyHistogram::bucket_of(upper), i) << "bucket " << i;
    ASSERT_EQ(LatencyHistogram::bucket_of(upper + 1), i + 1) << "bucket " << i;
  }
  EXPECT_EQ(LatencyHistogram::bucket_of(~std::uint64_t{0}), LatencyHistogram::kBuckets - 1);
}

TEST(LatencyHistogram, PercentilesOfAUniformDistribution) {
  LatencyHistogram h;
  for (std::int64_t v = 1; v <= 100'000; ++v) h.record(v);
  const auto s = h.summary();
  EXPECT_EQ(s.count, 100'000u);
  EXPECT_LE(rel_error(s.p50_ns, 50'000), 0.0625);
  EXPECT_LE(rel_error(s.p99_ns, 99'000), 0.0625);
  EXPECT_LE(rel_error(s.p999_ns, 99'900), 0.0625);
  EXPECT_GE(s.p50_ns, 50'000);  // an upper bound of the true percentile
  EXPECT_EQ(s.max_ns, 100'000);
  EXPECT_EQ(s.mean_ns, 50'000);
}

TEST(LatencyHistogram, TailOfABimodalDistribution) {
  // 99 % at 10 us, 1 % at 5 ms (a host hiccup): p50 and p99 see 10 us, p99.9 sees 5 ms.
  LatencyHistogram h;
  for (int i = 0; i < 9900; ++i) h.record(10'000);
  for (int i = 0; i < 100; ++i) h.record(5'000'000);
  const auto s = h.summary();
  EXPECT_LE(rel_error(s.p50_ns, 10'000), 0.0625);
  EXPECT_LE(rel_error(s.p99_ns, 10'000), 0.0625);
  EXPECT_LE(rel_error(s.p999_ns, 5'000'000), 0.0625);
  EXPECT_EQ(s.max_ns, 5'000'000);
  EXPECT_EQ(h.quantile(0.0), 10'239);  // upper bound of the bucket [9728, 10239] holding 10 000
}

TEST(LatencyHistogram, NegativeAndHugeValuesAreClamped) {
  LatencyHistogram h;
  h.record(-5);
  h.record(std::int64_t{1} << 50);
  EXPECT_EQ(h.count(), 2u);
  EXPECT_EQ(h.quantile(0.0), 0);
  EXPECT_EQ(h.max(), std::int64_t{1} << 50);
}

TEST_F(MonitorTest, MissesCountedAndFaultRaisedAndClearedAtTheRightCycle) {
  ThreadMonitor m(config(), clock_);
  run_cycle(m, 500'000);  // on time
  EXPECT_EQ(m.faults(), 0u);
  run_cycle(m, 900'000);  // miss 1 (past the 0.8 ms deadline, within the period)
  run_cycle(m, 900'000);  // miss 2
  EXPECT_FALSE(m.has(Fault::kDeadlineMiss));
  run_cycle(m, 900'000);  // miss 3: raised here
  EXPECT_TRUE(m.has(Fault::kDeadlineMiss));
  run_cycle(m, 100'000);  // on time 1 of 2: still raised
  EXPECT_TRUE(m.has(Fault::kDeadlineMiss));
  run_cycle(m, 100'000);  // on time 2: cleared here
  EXPECT_FALSE(m.has(Fault::kDeadlineMiss));
  const auto st = m.snapshot();
  EXPECT_EQ(st.cycles, 6u);
  EXPECT_EQ(st.missed_deadlines, 3u);
  EXPECT_EQ(st.overruns, 0u);
  EXPECT_EQ(st.fault_raises[0], 1u);
  EXPECT_EQ(st.consecutive_misses, 0u);
}

TEST_F(MonitorTest, AMissStreakInterruptedByAnOnTimeCycleRaisesNothing) {
  ThreadMonitor m(config(), clock_);
  for (int i = 0; i < 10; ++i) {
    run_cycle(m, 900'000);
    run_cycle(m, 900'000);
    run_cycle(m, 100'000);
  }
  EXPECT_EQ(m.faults(), 0u);
  EXPECT_EQ(m.snapshot().missed_deadlines, 20u);
}

TEST_F(MonitorTest, OverrunCountsTheCycleAndTheSkippedReleases) {
  ThreadMonitor m(config(), clock_);
  run_cycle(m, 3'500'000);  // ends 3.5 periods after its release
  const auto st = m.snapshot();
  EXPECT_EQ(st.overruns, 1u);
  EXPECT_EQ(st.skipped_periods, 3u);
  EXPECT_EQ(st.missed_deadlines, 1u);
  EXPECT_EQ(st.exec_time.max_ns, 3'480'000);
  EXPECT_EQ(st.wake_latency.max_ns, 20'000);
}

TEST_F(MonitorTest, StaleInputRaisedOnTheStaleCycleAndClearedOnTheFreshOne) {
  ThreadMonitor m(config(), clock_);
  run_cycle(m, 100'000, 4 * kMs);
  EXPECT_FALSE(m.has(Fault::kInputStale));
  run_cycle(m, 100'000, 6 * kMs);
  EXPECT_TRUE(m.has(Fault::kInputStale));
  run_cycle(m, 100'000, kNoInput);  // no input at all while a limit is set: stale too
  EXPECT_TRUE(m.has(Fault::kInputStale));
  run_cycle(m, 100'000, 2 * kMs);
  EXPECT_FALSE(m.has(Fault::kInputStale));
  const auto st = m.snapshot();
  EXPECT_EQ(st.stale_inputs, 2u);
  EXPECT_EQ(st.fault_raises[1], 1u);
  EXPECT_EQ(st.input_age.count, 3u);
  EXPECT_EQ(st.input_age.max_ns, 6 * kMs);
}

TEST_F(MonitorTest, StallRaisedBySupervisorAndClearedByTheNextCycle) {
  ThreadMonitor m(config(), clock_);  // stall_after defaults to 5 periods
  run_cycle(m, 100'000);
  clock_.advance_ns(5 * kMs);
  EXPECT_EQ(m.check(), 0u);
  clock_.advance_ns(1);
  EXPECT_EQ(m.check(), static_cast<std::uint32_t>(Fault::kStalled));
  EXPECT_EQ(lfc::rt::fault_names(m.faults()), "stalled");
  next_release_ = clock_.now_ns();
  run_cycle(m, 100'000);
  EXPECT_FALSE(m.has(Fault::kStalled));
}

TEST_F(MonitorTest, NeverStartedThreadStallsFromCreation) {
  ThreadMonitor m(config(), clock_);
  clock_.advance_ns(6 * kMs);
  EXPECT_TRUE(m.check() & static_cast<std::uint32_t>(Fault::kStalled));
}

TEST(MonitorConfig, InvalidFieldsAreNamed) {
  MonitorConfig c;
  c.name = "att";
  c.period_ns = 1000;
  c.deadline_ns = 2000;
  try {
    c.validate();
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "deadline monitor 'att': deadline_ns = 2000 is invalid (must be in (0, period_ns], or 0 for = period)");
  }
  c.deadline_ns = 0;
  c.period_ns = 0;
  EXPECT_THROW(c.validate(), std::invalid_argument);
}

TEST(FaultNames, ListsEverySetBit) {
  EXPECT_EQ(lfc::rt::fault_names(0), "");
  EXPECT_EQ(lfc::rt::fault_names(7), "deadline_miss,input_stale,stalled");
  EXPECT_STREQ(lfc::rt::fault_name(Fault::kInputStale), "input_stale");
}

// A telemetry thread snapshots continuously while the RT thread records: the counters it sees
// never go backwards and the final snapshot is exact.
TEST(ThreadMonitorConcurrency, SnapshotsWhileRecordingAreMonotonicAndFinalIsExact) {
  MonitorConfig c;
  c.name = "stress";
  c.period_ns = kMs;
  FakeClock clock;
  ThreadMonitor m(c, clock);
  const std::uint64_t n = lfc::rt::test::scaled(1'000'000);
  std::atomic<bool> done{false};
  std::atomic<bool> reading{false};
  std::uint64_t backwards = 0;
  std::uint64_t snapshots = 0;
  std::thread reader([&] {
    std::uint64_t last = 0;
    do {
      const auto st = m.snapshot();
      if (st.cycles < last) ++backwards;
      last = st.cycles;
      ++snapshots;
      reading.store(true, std::memory_order_release);
    } while (!done.load(std::memory_order_acquire));
  });
  // The writer starts only once the reader is taking snapshots, so they overlap however the
  // scheduler places the two threads.
  while (!reading.load(std::memory_order_acquire)) std::this_thread::yield();
  for (std::uint64_t i = 0; i < n; ++i) {
    CycleSample s;
    s.planned_ns = static_cast<std::int64_t>(i) * kMs;
    s.woke_ns = s.planned_ns + 1000;
    s.end_ns = s.planned_ns + (i % 100 == 0 ? 2 * kMs : 1000 + static_cast<std::int64_t>(i % 1000));
    m.record(s);
  }
  done.store(true, std::memory_order_release);
  reader.join();
  const auto st = m.snapshot();
  EXPECT_EQ(backwards, 0u);
  EXPECT_GT(snapshots, 0u);
  EXPECT_EQ(st.cycles, n);
  EXPECT_EQ(st.missed_deadlines, n / 100);
  EXPECT_EQ(st.overruns, n / 100);
  EXPECT_EQ(st.exec_time.count, n);
}

TEST(MonitorBoard, CombinesEveryThreadsFaultsIntoOneWord) {
  FakeClock clock;
  MonitorConfig a;
  a.name = "pos";
  a.period_ns = kMs;
  a.miss_fault_after = 1;
  MonitorConfig b = a;
  b.name = "att";
  ThreadMonitor pos(a, clock);
  ThreadMonitor att(b, clock);
  lfc::rt::MonitorBoard board;
  EXPECT_EQ(board.add(pos), 0u);
  EXPECT_EQ(board.add(att), 1u);
  EXPECT_EQ(board.poll(), 0u);

  CycleSample late;
  late.planned_ns = 0;
  late.woke_ns = 0;
  late.end_ns = 2 * kMs;
  att.record(late);
  clock.set_ns(2 * kMs);
  EXPECT_EQ(board.poll(), lfc::rt::MonitorBoard::bit(1, Fault::kDeadlineMiss));
  clock.set_ns(8 * kMs);  // pos never ran: stalled after 5 periods; att's last cycle ended at 2 ms
  const std::uint64_t word = board.poll();
  EXPECT_EQ(word, lfc::rt::MonitorBoard::bit(0, Fault::kStalled) | lfc::rt::MonitorBoard::bit(1, Fault::kDeadlineMiss) |
                      lfc::rt::MonitorBoard::bit(1, Fault::kStalled));
  EXPECT_EQ(board.describe(word), "pos:stalled att:deadline_miss,stalled");
  EXPECT_EQ(board.faults(), word);
}

TEST(MonitorBoard, RefusesMoreThanItsCapacity) {
  FakeClock clock;
  MonitorConfig c;
  c.name = "t";
  c.period_ns = kMs;
  std::vector<std::unique_ptr<ThreadMonitor>> monitors;
  lfc::rt::MonitorBoard board;
  for (std::size_t i = 0; i < lfc::rt::MonitorBoard::kMaxThreads; ++i) {
    monitors.push_back(std::make_unique<ThreadMonitor>(c, clock));
    board.add(*monitors.back());
  }
  ThreadMonitor extra(c, clock);
  EXPECT_THROW(board.add(extra), std::length_error);
}
