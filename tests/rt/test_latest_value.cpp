#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <thread>
#include <vector>

#include "lfc/rt/event.hpp"
#include "lfc/rt/latest_value.hpp"
#include "stress_scale.hpp"

using lfc::rt::Event;
using lfc::rt::LatestValue;
using lfc::rt::WaitResult;
using lfc::rt::test::scaled;

namespace {

// 80 bytes: ten words, so a torn copy (half old, half new) is visible.
using State = lfc::rt::test::Checked<8>;

}  // namespace

TEST(LatestValue, NothingBeforeTheFirstWrite) {
  LatestValue<State> lv;
  State s = State::make(7);
  EXPECT_EQ(lv.read(s), 0u);
  EXPECT_EQ(s.seq, 7u);  // untouched
  EXPECT_EQ(lv.version(), 0u);
}

TEST(LatestValue, ReadReturnsTheNewestWriteAndItsVersion) {
  LatestValue<State> lv;
  for (std::uint64_t i = 1; i <= 10; ++i) lv.write(State::make(100 + i));
  State s;
  EXPECT_EQ(lv.read(s), 10u);
  EXPECT_EQ(s.seq, 110u);
  EXPECT_TRUE(s.whole());
  EXPECT_EQ(lv.version(), 10u);
  EXPECT_EQ(lv.failed_reads(), 0u);
}

TEST(LatestValue, WriteSignalsTheAttachedEvent) {
  Event ev;
  LatestValue<int> lv(&ev);
  EXPECT_EQ(ev.wait_for(1'000'000), WaitResult::kTimeout);
  lv.write(1);
  lv.write(2);  // coalesces with the first
  EXPECT_EQ(ev.wait_for(1'000'000'000), WaitResult::kSignaled);
  EXPECT_EQ(ev.wait_for(1'000'000), WaitResult::kTimeout);
  EXPECT_EQ(ev.signals(), 2u);
  EXPECT_GT(ev.last_signal_ns(), 0);
}

// One writer, three readers hammering one LatestValue<State, Slots>: no reader ever sees a torn
// value, versions never go backwards, and the version always matches the value's own sequence.
template <std::size_t Slots>
void stress_one_writer_three_readers(std::uint64_t n) {
  auto lv = std::make_unique<LatestValue<State, Slots>>();
  std::atomic<bool> done{false};
  std::atomic<int> started{0};
  constexpr int kReaders = 3;
  std::array<std::uint64_t, kReaders> torn{}, backwards{}, mismatched{}, reads{};
  std::array<std::atomic<std::uint64_t>, kReaders> last_seen{};
  std::vector<std::thread> readers;
  for (int r = 0; r < kReaders; ++r) {
    readers.emplace_back([&, r] {
      std::uint64_t last = 0;
      State s;
      started.fetch_add(1);
      while (!done.load(std::memory_order_acquire)) {
        const std::uint64_t v = lv->read(s);
        if (v == 0) continue;
        ++reads[static_cast<std::size_t>(r)];
        if (!s.whole()) ++torn[static_cast<std::size_t>(r)];
        if (v < last) ++backwards[static_cast<std::size_t>(r)];
        if (s.seq != v) ++mismatched[static_cast<std::size_t>(r)];
        last = v;
        last_seen[static_cast<std::size_t>(r)].store(v, std::memory_order_relaxed);
      }
    });
  }
  while (started.load() < kReaders) std::this_thread::yield();
  for (std::uint64_t i = 1; i <= n; ++i) lv->write(State::make(i));
  // Let every reader see the final value at least once before stopping them.
  while (true) {
    bool all = true;
    for (const auto& seen : last_seen) all = all && seen.load(std::memory_order_relaxed) == n;
    if (all) break;
    std::this_thread::yield();
  }
  done.store(true, std::memory_order_release);
  for (auto& t : readers) t.join();
  State last;
  EXPECT_EQ(lv->read(last), n);
  EXPECT_EQ(last.seq, n);
  for (int r = 0; r < kReaders; ++r) {
    const auto i = static_cast<std::size_t>(r);
    EXPECT_EQ(torn[i], 0u) << "reader " << r;
    EXPECT_EQ(backwards[i], 0u) << "reader " << r;
    EXPECT_EQ(mismatched[i], 0u) << "reader " << r;
    EXPECT_GT(reads[i], 0u) << "reader " << r << " never read";
  }
  std::printf("latest-value stress (%zu slots): %llu writes, reads per reader %llu/%llu/%llu, "
              "failed (gave up) %llu\n",
              Slots, static_cast<unsigned long long>(n), static_cast<unsigned long long>(reads[0]),
              static_cast<unsigned long long>(reads[1]), static_cast<unsigned long long>(reads[2]),
              static_cast<unsigned long long>(lv->failed_reads()));
}

TEST(LatestValue, OneWriterThreeReadersNeverTorn) { stress_one_writer_three_readers<4>(scaled(2'000'000)); }

// With only two slots the writer laps the ring during almost every preempted read, so a reader
// often finds its slot holding a newer write than the latest_ it started from. It must not return
// that one: the next read would follow latest_ and go backwards.
TEST(LatestValue, TwoSlotRingLappedByTheWriterNeverGoesBackwards) {
  stress_one_writer_three_readers<2>(scaled(2'000'000));
}
