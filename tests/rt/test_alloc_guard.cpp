// Links lfc::rt_alloc_guard: the counting allocator replaces operator new (and malloc outside
// sanitizer builds) for this whole test binary.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "lfc/rt/alloc_guard.hpp"
#include "lfc/rt/deadline_monitor.hpp"
#include "lfc/rt/event.hpp"
#include "lfc/rt/latest_value.hpp"
#include "lfc/rt/spsc_queue.hpp"
#include "lfc/rt/thread.hpp"
#include "stress_scale.hpp"

namespace guard = lfc::rt::alloc_guard;
using guard::RtSectionGuard;

namespace {

// Out of line and through a volatile pointer, so the compiler cannot elide the new/delete pair.
void* volatile g_sink = nullptr;
[[gnu::noinline]] void allocate_with_new(std::size_t bytes) {
  auto* p = new char[bytes];
  g_sink = p;
  delete[] static_cast<char*>(g_sink);
}
[[gnu::noinline]] void allocate_with_malloc(std::size_t bytes) {
  g_sink = std::malloc(bytes);
  std::free(g_sink);
}

class AllocGuardTest : public ::testing::Test {
 protected:
  void SetUp() override {
    guard::disarm();
    guard::set_on_violation(guard::OnViolation::kCount);
    guard::reset();
  }
  void TearDown() override { guard::disarm(); }
};

}  // namespace

TEST_F(AllocGuardTest, InstalledInThisBinary) {
  EXPECT_TRUE(guard::installed());
  EXPECT_EQ(guard::malloc_hooked(), !lfc::rt::test::kSanitized);
}

TEST_F(AllocGuardTest, CatchesNewInsideAMarkedSectionAfterArming) {
  guard::arm();
  {
    const RtSectionGuard rt;
    allocate_with_new(123);
  }
  const auto c = guard::counters();
  EXPECT_EQ(c.violations, 1u);
  EXPECT_EQ(c.last_violation_bytes, 123u);
}

TEST_F(AllocGuardTest, QuietOutsideSectionsAndBeforeArming) {
  {
    const RtSectionGuard rt;  // not armed yet: start-up allocations are fine
    allocate_with_new(64);
  }
  guard::arm();
  allocate_with_new(64);  // armed, but not in an RT section
  std::vector<int> v(1000, 1);
  g_sink = v.data();  // used, so Clang does not elide the vector's allocation as it may an unused one
  const auto c = guard::counters();
  EXPECT_EQ(c.violations, 0u);
  EXPECT_GE(c.allocations, 3u);  // they were all counted as allocations
  EXPECT_EQ(guard::section_depth(), 0);
}

TEST_F(AllocGuardTest, CatchesMallocWhenHooked) {
  guard::arm();
  {
    const RtSectionGuard rt;
    allocate_with_malloc(77);
  }
  // Sanitizer builds own malloc: there only operator new is counted.
  EXPECT_EQ(guard::counters().violations, guard::malloc_hooked() ? 1u : 0u);
}

TEST_F(AllocGuardTest, CatchesLibraryAllocationsLikeStringGrowth) {
  std::string s;
  guard::arm();
  {
    const RtSectionGuard rt;
    s.assign(200, 'x');  // beyond the small-string buffer
  }
  EXPECT_GE(guard::counters().violations, 1u);
}

TEST_F(AllocGuardTest, SectionsNestAndArePerThread) {
  guard::arm();
  std::atomic<int> other_depth{-1};
  {
    const RtSectionGuard outer;
    {
      const RtSectionGuard inner;
      EXPECT_EQ(guard::section_depth(), 2);
    }
    EXPECT_EQ(guard::section_depth(), 1);
    guard::disarm();  // the std::thread itself allocates; allow it
    std::thread t([&] { other_depth.store(guard::section_depth()); });
    t.join();
  }
  EXPECT_EQ(other_depth.load(), 0);
  EXPECT_EQ(guard::counters().violations, 0u);
}

// The runtime's own RT-side operations allocate nothing once constructed.
TEST_F(AllocGuardTest, RuntimePrimitivesDoNotAllocate) {
  auto queue = std::make_unique<lfc::rt::SpscQueue<std::uint64_t, 64>>();
  lfc::rt::Event ev;
  auto latest = std::make_unique<lfc::rt::LatestValue<std::array<double, 12>>>(&ev);
  lfc::rt::MonitorConfig mc;
  mc.name = "m";
  mc.period_ns = 1'000'000;
  auto monitor = std::make_unique<lfc::rt::ThreadMonitor>(mc);
  guard::arm();
  {
    const RtSectionGuard rt;
    for (std::uint64_t i = 0; i < 1000; ++i) {
      (void)queue->try_push(i);
      std::uint64_t out = 0;
      (void)queue->try_pop(out);
      latest->write(std::array<double, 12>{static_cast<double>(i)});
      std::array<double, 12> v{};
      (void)latest->read(v);
      (void)ev.wait_for(0);
      lfc::rt::CycleSample s;
      s.planned_ns = static_cast<std::int64_t>(i) * 1'000'000;
      s.woke_ns = s.planned_ns + 10;
      s.end_ns = s.planned_ns + 100;
      monitor->record(s);
      (void)monitor->check();
    }
  }
  EXPECT_EQ(guard::counters().violations, 0u);
}

// RtThread marks its loop: a body that allocates is caught, a clean one is not. This is the check
// the daemon's end-to-end tests make on its four loops.
TEST_F(AllocGuardTest, RtThreadLoopIsAMarkedSection) {
  lfc::rt::ThreadConfig c;
  c.name = "guarded";
  c.period_ns = 2'000'000;
  c.lock_memory = false;
  std::atomic<int> cycles{0};
  std::atomic<bool> allocate{false};
  lfc::rt::RtThread t(c, [&](lfc::rt::CycleContext&) {
    if (allocate.load()) allocate_with_new(32);
    cycles.fetch_add(1);
  });
  t.start();
  guard::arm();
  const auto wait_cycles = [&](int n) {
    const int target = cycles.load() + n;
    while (cycles.load() < target) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  };
  wait_cycles(5);
  EXPECT_EQ(guard::counters().violations, 0u);
  allocate.store(true);
  wait_cycles(3);
  allocate.store(false);
  guard::disarm();
  t.stop();
  EXPECT_GE(guard::counters().violations, 2u);
}

TEST(AllocGuardDeathTest, AbortModeStopsAtTheFirstViolation) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_DEATH(
      {
        guard::set_on_violation(guard::OnViolation::kAbort);
        guard::arm();
        const RtSectionGuard rt;
        allocate_with_new(40);
      },
      "40-byte heap allocation inside an RT section");
}
