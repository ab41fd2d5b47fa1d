// Benchmarks of the lock-free buffers, printed next to rigtorp SPSCQueue's published 133 ns
// round trip (Ryzen 9 3900X, both threads on one chiplet; /work/shared/reference/field-numbers.md).
// Round trip: the main thread pushes into queue A, an echo thread pops it and pushes it into
// queue B, the main thread pops it from B: one iteration = one round trip.
// On a shared 2-vCPU VM both spinning threads compete with other load: read the figures as
// orders of magnitude, and compare our queue with Boost.Lockfree in the same run.
#include <benchmark/benchmark.h>
#include <pthread.h>
#include <sched.h>

#include <array>
#include <atomic>
#include <boost/lockfree/spsc_queue.hpp>
#include <cstdio>
#include <memory>
#include <thread>

#include "lfc/rt/latest_value.hpp"
#include "lfc/rt/spsc_queue.hpp"

namespace {

constexpr const char* kRigtorp = "rigtorp SPSCQueue round trip: 133 ns (Ryzen 9 3900X)";

void pin(unsigned cpu) {
  if (std::thread::hardware_concurrency() < 2) return;
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  pthread_setaffinity_np(pthread_self(), sizeof set, &set);
}

template <typename PushA, typename PopA, typename PushB, typename PopB>
void round_trip(benchmark::State& state, PushA push_a, PopA pop_a, PushB push_b, PopB pop_b) {
  std::atomic<bool> stop{false};
  std::thread echo([&] {
    pin(1);
    int v = 0;
    while (!stop.load(std::memory_order_relaxed)) {
      if (pop_a(v)) {
        while (!push_b(v)) {
        }
      }
    }
  });
  pin(0);
  int i = 0;
  for (auto _ : state) {
    while (!push_a(i)) {
    }
    int back = 0;
    while (!pop_b(back)) {
    }
    benchmark::DoNotOptimize(back);
    ++i;
  }
  stop.store(true);
  echo.join();
  state.SetLabel(kRigtorp);
}

void BM_SpscQueueRoundTrip(benchmark::State& state) {
  auto a = std::make_unique<lfc::rt::SpscQueue<int, 1024>>();
  auto b = std::make_unique<lfc::rt::SpscQueue<int, 1024>>();
  round_trip(
      state, [&](int v) { return a->try_push(v); }, [&](int& v) { return a->try_pop(v); },
      [&](int v) { return b->try_push(v); }, [&](int& v) { return b->try_pop(v); });
}

void BM_BoostSpscQueueRoundTrip(benchmark::State& state) {
  using Q = boost::lockfree::spsc_queue<int, boost::lockfree::capacity<1024>>;
  auto a = std::make_unique<Q>();
  auto b = std::make_unique<Q>();
  round_trip(
      state, [&](int v) { return a->push(v); }, [&](int& v) { return a->pop(v); },
      [&](int v) { return b->push(v); }, [&](int& v) { return b->pop(v); });
}

// One thread pushing and popping: the instruction cost of an operation pair, without the
// cross-core transfer (stable even on a loaded host).
void BM_SpscQueuePushPop(benchmark::State& state) {
  auto q = std::make_unique<lfc::rt::SpscQueue<int, 1024>>();
  int v = 0;
  for (auto _ : state) {
    (void)q->try_push(v);
    (void)q->try_pop(v);
    benchmark::DoNotOptimize(v);
  }
}

void BM_BoostSpscQueuePushPop(benchmark::State& state) {
  auto q = std::make_unique<boost::lockfree::spsc_queue<int, boost::lockfree::capacity<1024>>>();
  int v = 0;
  for (auto _ : state) {
    (void)q->push(v);
    (void)q->pop(v);
    benchmark::DoNotOptimize(v);
  }
}

using Pose = std::array<double, 13>;  // position, velocity, quaternion, rate: a typical state

void BM_LatestValueWrite(benchmark::State& state) {
  auto lv = std::make_unique<lfc::rt::LatestValue<Pose>>();
  Pose p{};
  for (auto _ : state) {
    p[0] += 1.0;
    lv->write(p);
  }
}

void BM_LatestValueRead(benchmark::State& state) {
  auto lv = std::make_unique<lfc::rt::LatestValue<Pose>>();
  lv->write(Pose{});
  Pose p{};
  for (auto _ : state) benchmark::DoNotOptimize(lv->read(p));
}

// A reader while another thread writes as fast as it can (the worst case for a seqlock).
void BM_LatestValueReadUnderWrites(benchmark::State& state) {
  auto lv = std::make_unique<lfc::rt::LatestValue<Pose>>();
  lv->write(Pose{});
  std::atomic<bool> stop{false};
  std::thread writer([&] {
    pin(1);
    Pose w{};
    while (!stop.load(std::memory_order_relaxed)) {
      w[0] += 1.0;
      lv->write(w);
    }
  });
  pin(0);
  Pose p{};
  std::uint64_t ok = 0;
  for (auto _ : state) ok += lv->read(p) != 0 ? 1 : 0;
  stop.store(true);
  writer.join();
  state.counters["failed_reads"] = static_cast<double>(lv->failed_reads());
  state.counters["ok_reads"] = static_cast<double>(ok);
}

}  // namespace

BENCHMARK(BM_SpscQueueRoundTrip)->UseRealTime();
BENCHMARK(BM_BoostSpscQueueRoundTrip)->UseRealTime();
BENCHMARK(BM_SpscQueuePushPop);
BENCHMARK(BM_BoostSpscQueuePushPop);
BENCHMARK(BM_LatestValueWrite);
BENCHMARK(BM_LatestValueRead);
BENCHMARK(BM_LatestValueReadUnderWrites)->UseRealTime();

int main(int argc, char** argv) {
  std::printf("reference: %s\n", kRigtorp);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
