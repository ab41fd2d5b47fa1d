#include <gtest/gtest.h>

#include <linux/capability.h>
#include <pthread.h>
#include <sched.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include "lfc/common/clock.hpp"
#include "lfc/common/config.hpp"
#include "lfc/rt/latest_value.hpp"
#include "lfc/rt/thread.hpp"
#include "../common/key_table.hpp"
#include "stress_scale.hpp"

using lfc::config::ConfigError;
using lfc::config::Section;
using lfc::rt::CycleContext;
using lfc::rt::Event;
using lfc::rt::LatestValue;
using lfc::rt::RtThread;
using lfc::rt::RunMode;
using lfc::rt::ThreadConfig;

namespace {

constexpr std::int64_t kMs = 1'000'000;

std::string config_error(const std::string& yaml) {
  try {
    (void)ThreadConfig::from_section(Section::load_string(yaml, "t.yaml"));
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

ThreadConfig periodic(const std::string& name, std::int64_t period_ns) {
  ThreadConfig c;
  c.name = name;
  c.period_ns = period_ns;
  c.lock_memory = false;  // the unit tests do not lock the test process's memory
  return c;
}

// Waits (polling, test side) until `pred` holds or `timeout_s` passes.
bool wait_until(const std::function<bool()>& pred, double timeout_s = 10.0) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < end) {
    if (pred()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return pred();
}

}  // namespace

TEST(ThreadConfig, ReadsEveryKey) {
  const auto c = ThreadConfig::from_section(Section::load_string(
      "name: pos\npriority: 80\ncpus: [1]\nmode: event\nperiod_us: 2000\ndeadline_us: 1500\n"
      "event_timeout_us: 20000\nstack_kib: 1024\nprefault_kib: 512\nlock_memory: false\n"
      "miss_fault_after: 4\nmiss_clear_after: 20\ninput_max_age_us: 30000\n",
      "t.yaml"));
  EXPECT_EQ(c.name, "pos");
  EXPECT_EQ(c.priority, 80);
  EXPECT_EQ(c.cpus, std::vector<int>{1});
  EXPECT_EQ(c.mode, RunMode::kEvent);
  EXPECT_EQ(c.period_ns, 2 * kMs);
  EXPECT_EQ(c.deadline_ns, 1'500'000);
  EXPECT_EQ(c.effective_event_timeout_ns(), 20 * kMs);
  EXPECT_EQ(c.stack_kib, 1024u);
  EXPECT_EQ(c.prefault_kib, 512u);
  EXPECT_FALSE(c.lock_memory);
  EXPECT_EQ(c.miss_fault_after, 4u);
  EXPECT_EQ(c.miss_clear_after, 20u);
  EXPECT_EQ(c.input_max_age_ns, 30 * kMs);
  EXPECT_EQ(c.monitor_config().stall_after_ns, 5 * 2 * kMs + 20 * kMs);
}

TEST(ThreadConfig, MinimalConfigGetsDefaults) {
  const auto c = ThreadConfig::from_section(Section::load_string("name: lfc\nperiod_us: 10000\n", "t.yaml"));
  EXPECT_EQ(c.priority, 0);
  EXPECT_TRUE(c.cpus.empty());
  EXPECT_EQ(c.mode, RunMode::kPeriodic);
  EXPECT_EQ(c.deadline_ns, 0);
  EXPECT_EQ(c.monitor_config().period_ns, 10 * kMs);
  EXPECT_TRUE(c.lock_memory);
}

TEST(ThreadConfig, BadValuesNameFileLineKeyAndReason) {
  EXPECT_EQ(config_error("name: pos\nperiod_us: 1000\npriority: 120\n"),
            "t.yaml:3: priority: 120 is out of range [0, 99]");
  EXPECT_EQ(config_error("name: pos\nperiod_us: 1000\nprio: 3\n"), "t.yaml:3: prio: unknown key");
  EXPECT_EQ(config_error("name: pos\nperiod_us: 1000\ndeadline_us: 2000\n"),
            "t.yaml:3: deadline_us: must not exceed period_us");
  EXPECT_EQ(config_error("name: position_controller\nperiod_us: 1000\n"),
            "t.yaml:1: name: 'position_controller' must be 1 to 15 characters (the kernel's thread-name limit)");
  EXPECT_EQ(config_error("name: pos\nperiod_us: 1000\nmode: sometimes\n"),
            "t.yaml:3: mode: 'sometimes' is not one of: periodic, event");
  EXPECT_EQ(config_error("name: pos\nperiod_us: 1000\ncpus: [0.5]\n"), "t.yaml:3: cpus: CPU numbers must be integers");
  EXPECT_EQ(config_error("name: pos\nperiod_us: 1000\nstack_kib: 128\nprefault_kib: 100\n"),
            "t.yaml:4: prefault_kib: must be at most stack_kib - 64");
  EXPECT_EQ(config_error("name: pos\n"), "t.yaml:1: period_us: required key is missing");
}

// One (key, range) table for loading and validate(): a value past each key's range is refused by
// both, naming the key in its unit (period_us, not period_ns) and the table's range.
TEST(ThreadConfig, LoadingAndValidateRefuseEachTableKeyOutsideItsRange) {
  lfc::test::expect_loading_refuses_each_key(ThreadConfig::integer_keys(), [](const std::string& key, const std::string& v) {
    const std::string period = key == "period_us" ? "" : "period_us: 1000\n";
    (void)ThreadConfig::from_section(Section::load_string("name: pos\n" + period + key + ": " + v + "\n", "t.yaml"));
  });
  lfc::test::expect_validation_refuses_each_key(
      ThreadConfig::integer_keys(), periodic("pos", kMs), [](const ThreadConfig& c) { c.validate(); },
      "rt thread 'pos': ");
}

TEST(ThreadConfig, ValidateNamesTheKeyOfARuleBetweenKeys) {
  ThreadConfig c = periodic("pos", kMs);
  c.deadline_ns = 2 * kMs;
  EXPECT_EQ(lfc::test::what_of([&] { c.validate(); }),
            "rt thread 'pos': deadline_us = 2000 is invalid (must not exceed period_us)");
}

TEST(RtThread, EventModeWithoutEventIsRejected) {
  ThreadConfig c = periodic("ev", kMs);
  c.mode = RunMode::kEvent;
  EXPECT_THROW(RtThread(c, [](CycleContext&) {}), std::invalid_argument);
}

// N periods give N cycles: every release is on the grid start + k * period (no drift), and
// cycles + skipped releases account for every period between the first and the last release.
TEST(RtThread, PeriodicReleasesStayOnTheGridAndCountEveryPeriod) {
  constexpr std::int64_t kPeriod = 2 * kMs;
  constexpr std::uint64_t kCycles = 100;
  std::vector<std::int64_t> planned(kCycles, 0);
  std::atomic<std::uint64_t> seen{0};
  RtThread t(periodic("grid", kPeriod), [&](CycleContext& ctx) {
    if (ctx.index < kCycles) planned[ctx.index] = ctx.planned_ns;
    seen.store(ctx.index + 1, std::memory_order_release);
  });
  t.start();
  ASSERT_TRUE(wait_until([&] { return seen.load(std::memory_order_acquire) >= kCycles; }));
  t.stop();
  const auto st = t.monitor().snapshot();
  for (std::uint64_t k = 1; k < kCycles; ++k) {
    ASSERT_EQ((planned[k] - planned[0]) % kPeriod, 0) << "release " << k << " is off the grid";
    ASSERT_GT(planned[k], planned[k - 1]);
  }
  const auto periods = static_cast<std::uint64_t>((planned[kCycles - 1] - planned[0]) / kPeriod);
  // Every period between the first and the 100th release is a cycle or a skipped release (a
  // loaded host can cause a few overruns; each one skips instead of drifting).
  EXPECT_GE(periods, kCycles - 1);
  EXPECT_LE(periods - (kCycles - 1), st.skipped_periods);
  if (st.skipped_periods == 0) {
    EXPECT_EQ(periods, kCycles - 1);
  }
  EXPECT_GE(st.cycles, kCycles);
  EXPECT_GT(st.wake_latency.count, 0u);
  EXPECT_GE(st.wake_latency.p50_ns, 0);
  std::printf("%s\n", t.monitor().format().c_str());
}

TEST(RtThread, OverrunIsDetectedCountedAndTheGridKept) {
  constexpr std::int64_t kPeriod = 5 * kMs;
  std::atomic<std::uint64_t> seen{0};
  std::vector<std::int64_t> planned(8, 0);
  RtThread t(periodic("overrun", kPeriod), [&](CycleContext& ctx) {
    if (ctx.index < planned.size()) planned[ctx.index] = ctx.planned_ns;
    if (ctx.index == 2) std::this_thread::sleep_for(std::chrono::milliseconds(17));  // 3.4 periods
    seen.store(ctx.index + 1, std::memory_order_release);
  });
  t.start();
  ASSERT_TRUE(wait_until([&] { return seen.load(std::memory_order_acquire) >= planned.size(); }));
  t.stop();
  const auto st = t.monitor().snapshot();
  EXPECT_GE(st.overruns, 1u);
  EXPECT_GE(st.missed_deadlines, 1u);
  EXPECT_GE(st.skipped_periods, 3u);
  EXPECT_GE(planned[3] - planned[2], 4 * kPeriod);  // the releases during the overrun were skipped
  for (std::size_t k = 1; k < planned.size(); ++k) EXPECT_EQ((planned[k] - planned[0]) % kPeriod, 0);
}

TEST(RtThread, StopJoinsWithinOnePeriod) {
  constexpr std::int64_t kPeriod = 300 * kMs;
  std::atomic<std::uint64_t> seen{0};
  RtThread t(periodic("stop", kPeriod), [&](CycleContext&) { seen.fetch_add(1); });
  t.start();
  ASSERT_TRUE(wait_until([&] { return seen.load() >= 1; }));
  EXPECT_TRUE(t.running());
  const std::int64_t t0 = lfc::mono_now_ns();
  t.stop();
  const std::int64_t took = lfc::mono_now_ns() - t0;
  EXPECT_FALSE(t.running());
  EXPECT_LT(took, kPeriod + 100 * kMs) << "stop took " << took / kMs << " ms";
  const std::uint64_t after = seen.load();
  std::this_thread::sleep_for(std::chrono::milliseconds(350));
  EXPECT_EQ(seen.load(), after) << "the body ran after stop()";
}

// A chain of two stages: a writer publishes into a LatestValue that signals an Event; the event
// thread runs once per new value (or on timeout) and sees the values in order.
TEST(RtThread, EventModeRunsOnEachNewValueAndTimesOut) {
  Event ev;
  LatestValue<std::int64_t> value(&ev);
  ThreadConfig c = periodic("chain", 10 * kMs);
  c.mode = RunMode::kEvent;
  c.event_timeout_ns = 30 * kMs;
  std::atomic<std::int64_t> last_seen{0};
  std::atomic<std::uint64_t> backwards{0};
  std::atomic<std::uint64_t> timeouts_seen{0};
  RtThread t(
      c,
      [&](CycleContext& ctx) {
        if (ctx.event_timeout) timeouts_seen.fetch_add(1);
        std::int64_t v = 0;
        if (value.read(v) != 0) {
          if (v < last_seen.load()) backwards.fetch_add(1);
          last_seen.store(v);
        }
      },
      &ev);
  t.start();
  for (std::int64_t i = 1; i <= 50; ++i) {
    value.write(i);
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  ASSERT_TRUE(wait_until([&] { return last_seen.load() == 50; }));
  ASSERT_TRUE(wait_until([&] { return timeouts_seen.load() >= 2; }));
  t.stop();
  const auto st = t.monitor().snapshot();
  EXPECT_EQ(backwards.load(), 0u);
  EXPECT_GE(st.cycles, 10u);
  EXPECT_LE(st.cycles - st.event_timeouts, 50u + 1);  // at most one cycle per signal (+ stop's wake)
  EXPECT_GE(st.event_timeouts, 2u);
  EXPECT_GT(st.wake_latency.count, 0u);
  std::printf("%s\n", t.monitor().format().c_str());
}

TEST(RtThread, EventModeStopsAtOnceDespiteALongTimeout) {
  Event ev;
  ThreadConfig c = periodic("evstop", 1000 * kMs);
  c.mode = RunMode::kEvent;
  c.event_timeout_ns = 10'000 * kMs;
  RtThread t(c, [](CycleContext&) {}, &ev);
  t.start();
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  const std::int64_t t0 = lfc::mono_now_ns();
  t.stop();
  EXPECT_LT(lfc::mono_now_ns() - t0, 500 * kMs);
  EXPECT_EQ(t.monitor().cycles(), 0u);  // the stop wake-up is not a cycle
}

// Either the host grants SCHED_FIFO (this container runs as root) and the thread really runs
// under it at the configured priority, or it was refused and exactly one warning says why.
TEST(RtThread, FifoPriorityAppliedOrOneWarning) {
  ThreadConfig c = periodic("fifo", 5 * kMs);
  c.priority = 10;
  std::atomic<int> policy{-1};
  std::atomic<int> prio{-1};
  RtThread t(c, [&](CycleContext&) {
    int p = 0;
    sched_param sp{};
    pthread_getschedparam(pthread_self(), &p, &sp);
    policy.store(p);
    prio.store(sp.sched_priority);
  });
  t.start();
  ASSERT_TRUE(wait_until([&] { return policy.load() != -1; }));
  t.stop();
  const auto report = lfc::rt::rt_privilege_report();
  if (t.got_fifo()) {
    EXPECT_EQ(policy.load(), SCHED_FIFO);
    EXPECT_EQ(prio.load(), 10);
    EXPECT_FALSE(report.fifo_refused);
  } else {
    EXPECT_EQ(policy.load(), SCHED_OTHER);
    EXPECT_TRUE(report.fifo_refused);
    EXPECT_EQ(report.warnings.size(), 1u);
  }
}

namespace {

// In a fresh child process: give up CAP_SYS_NICE/CAP_IPC_LOCK (all capabilities) and lower
// RLIMIT_RTPRIO and RLIMIT_MEMLOCK, as for an unprivileged user; then start two RT threads.
// Exit code 0 when they ran anyway with exactly one warning per missing privilege.
int run_without_privileges() {
  const rlimit rtprio{0, 0};
  const rlimit memlock{64 * 1024, 64 * 1024};
  if (setrlimit(RLIMIT_RTPRIO, &rtprio) != 0 || setrlimit(RLIMIT_MEMLOCK, &memlock) != 0) return 10;
  __user_cap_header_struct header{_LINUX_CAPABILITY_VERSION_3, 0};
  __user_cap_data_struct data[2] = {};
  if (syscall(SYS_capset, &header, data) != 0) return 11;

  std::atomic<int> cycles{0};
  ThreadConfig c;
  c.name = "noprivA";
  c.priority = 50;
  c.period_ns = 2 * kMs;
  c.lock_memory = true;
  RtThread a(c, [&](CycleContext&) { cycles.fetch_add(1); });
  c.name = "noprivB";
  RtThread b(c, [&](CycleContext&) { cycles.fetch_add(1); });
  a.start();
  b.start();
  if (!wait_until([&] { return cycles.load() >= 10; })) return 12;
  a.stop();
  b.stop();
  const auto r = lfc::rt::rt_privilege_report();
  if (!r.fifo_refused) return 13;
  if (a.got_fifo() || b.got_fifo()) return 14;
  // ASan/TSan intercept mlockall() and make it a successful no-op: no memory warning there.
  const bool expect_mlock_warning = !lfc::rt::test::kSanitized;
  if (r.mlock_failed != expect_mlock_warning || r.memory_locked == expect_mlock_warning) return 18;
  if (r.warnings.size() != (expect_mlock_warning ? 2U : 1U)) return 15;
  const auto& fifo = r.warnings.back();
  if (fifo.find("CAP_SYS_NICE") == std::string::npos || fifo.find("RLIMIT_RTPRIO") == std::string::npos) return 17;
  if (expect_mlock_warning) {
    const auto& mlock = r.warnings.front();
    if (mlock.find("CAP_IPC_LOCK") == std::string::npos || mlock.find("RLIMIT_MEMLOCK") == std::string::npos)
      return 16;
  }
  for (const auto& w : r.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
  return 0;
}

}  // namespace

TEST(RtThreadDeathTest, StartsWithoutPrivilegesWithOneWarningEach) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(std::exit(run_without_privileges()), ::testing::ExitedWithCode(0), "CAP_SYS_NICE");
}

TEST(RtThread, UnavailableCpuStartsAnywayWithAWarning) {
  ThreadConfig c = periodic("cpu", 5 * kMs);
  c.cpus = {CPU_SETSIZE - 1};  // no machine here has 1024 CPUs
  std::atomic<int> cycles{0};
  RtThread t(c, [&](CycleContext&) { cycles.fetch_add(1); });
  t.start();
  ASSERT_TRUE(wait_until([&] { return cycles.load() >= 2; }));
  t.stop();
  EXPECT_FALSE(t.got_affinity());
  const auto report = lfc::rt::rt_privilege_report();
  EXPECT_TRUE(report.affinity_failed);
  ASSERT_FALSE(report.warnings.empty());
  EXPECT_NE(report.warnings.back().find("CPU affinity {1023}"), std::string::npos) << report.warnings.back();
}

// Threads created without an explicit stack size (a library's) get the default set at start-up,
// not glibc's 8 MiB that mlockall would make resident.
TEST(RtThread, DefaultStackOfLibraryThreadsIsTheOneSet) {
  auto stack_of_new_thread = [] {
    std::size_t size = 0;
    std::thread t([&size] {
      pthread_attr_t attr;
      ASSERT_EQ(pthread_getattr_np(pthread_self(), &attr), 0);
      ASSERT_EQ(pthread_attr_getstacksize(&attr, &size), 0);
      pthread_attr_destroy(&attr);
    });
    t.join();
    return size;
  };
  const std::size_t before = stack_of_new_thread();
  ASSERT_TRUE(lfc::rt::set_default_thread_stack(1024 * 1024));
  EXPECT_EQ(stack_of_new_thread(), 1024u * 1024u);
  EXPECT_FALSE(lfc::rt::set_default_thread_stack(1)) << "below PTHREAD_STACK_MIN is refused";
  EXPECT_EQ(stack_of_new_thread(), 1024u * 1024u) << "a refused size changes nothing";
  ASSERT_TRUE(lfc::rt::set_default_thread_stack(before));
}

// A body that waits for its own input (the mocap thread's DDS WaitSet): the thread gets the same
// set-up as every RT thread (here: its stack size and name), each wait that ends with input is a
// cycle with the body's own planned time, and stop() unblocks a long wait at once.
TEST(RtThread, AWaitingBodyGetsTheCommonSetUpAndStopUnblocksItsWait) {
  ThreadConfig c;
  c.name = "waiting";
  c.mode = RunMode::kEvent;
  c.period_ns = 10 * kMs;
  c.event_timeout_ns = 30'000 * kMs;  // 30 s: stop() must not wait for it
  c.stack_kib = 1536;
  c.prefault_kib = 128;
  c.lock_memory = false;
  Event input;
  std::atomic<std::size_t> stack_bytes{0};
  std::atomic<bool> named{false};
  std::atomic<std::uint64_t> with_input{0};
  RtThread t(c, lfc::rt::WaitingBody{[&](CycleContext& ctx, std::int64_t timeout) {
                                       if (ctx.index == 0) {
                                         pthread_attr_t attr;
                                         std::size_t size = 0;
                                         if (pthread_getattr_np(pthread_self(), &attr) == 0) {
                                           pthread_attr_getstacksize(&attr, &size);
                                           pthread_attr_destroy(&attr);
                                         }
                                         stack_bytes.store(size);
                                         char name[16] = {};
                                         pthread_getname_np(pthread_self(), name, sizeof name);
                                         named.store(std::string(name) == "waiting");
                                       }
                                       const std::int64_t start = lfc::mono_now_ns();
                                       const auto r = input.wait_for(timeout, start);
                                       ctx.woke_ns = lfc::mono_now_ns();
                                       ctx.event_timeout = r != lfc::rt::WaitResult::kSignaled;
                                       ctx.planned_ns = ctx.event_timeout ? start + timeout : input.last_signal_ns();
                                       if (!ctx.event_timeout) with_input.fetch_add(1);
                                     },
                                     [&] { input.signal(); }});
  t.start();
  for (int i = 0; i < 3; ++i) {
    const std::uint64_t before = with_input.load();
    input.signal();
    ASSERT_TRUE(wait_until([&] { return with_input.load() > before; }));
  }
  ASSERT_TRUE(wait_until([&] { return t.monitor().snapshot().cycles >= 3; }));
  const auto stop_start = std::chrono::steady_clock::now();
  t.stop();
  const auto stop_took = std::chrono::steady_clock::now() - stop_start;
  EXPECT_LT(stop_took, std::chrono::seconds(5)) << "stop() waited for the body's 30 s timeout";
  EXPECT_EQ(t.monitor().snapshot().cycles, 3u) << "the wait stop() ended is not a cycle";
  EXPECT_GE(stack_bytes.load(), 1536u * 1024u);
  EXPECT_LT(stack_bytes.load(), 2048u * 1024u);
  EXPECT_TRUE(named.load());
}

TEST(RtThread, AWaitingBodyNeedsEventModeAndBothFunctions) {
  ThreadConfig c;
  c.name = "waiting";
  c.mode = RunMode::kPeriodic;
  const lfc::rt::WaitingBody body{[](CycleContext&, std::int64_t) {}, [] {}};
  EXPECT_THROW((RtThread{c, body}), std::invalid_argument);
  c.mode = RunMode::kEvent;
  EXPECT_THROW((RtThread{c, lfc::rt::WaitingBody{[](CycleContext&, std::int64_t) {}, nullptr}}), std::invalid_argument);
  EXPECT_NO_THROW((RtThread{c, body}));
}

// threads.others_cpus (lfcd): a CPU list key of any section, as `cpus` is read.
TEST(CpuList, AnyKeyIsReadAsIntegerCpusAndBadOnesAreNamed) {
  const Section s = Section::load_string("others_cpus: [0, 1]\nbad: [1.5]\nneg: [-1]\n", "l.yaml");
  EXPECT_EQ(lfc::rt::cpus_from_section(s, "others_cpus"), (std::vector<int>{0, 1}));
  EXPECT_TRUE(lfc::rt::cpus_from_section(s, "absent").empty());
  try {
    (void)lfc::rt::cpus_from_section(s, "bad");
    FAIL() << "1.5 was taken as a CPU";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "l.yaml:2: bad: CPU numbers must be integers");
  }
  EXPECT_THROW((void)lfc::rt::cpus_from_section(s, "neg"), ConfigError);
}

// What lfcd does with threads.others_cpus: the thread that confines itself and every thread it
// creates afterwards run on the set; it is told the CPUs it had, to give to the RT threads.
TEST(CpuList, ConfiningReachesTheThreadsCreatedAfterAndReturnsTheOldSet) {
  cpu_set_t mine;
  ASSERT_EQ(::sched_getaffinity(0, sizeof mine, &mine), 0);
  int first = -1;
  for (int c = 0; c < CPU_SETSIZE && first < 0; ++c) {
    if (CPU_ISSET(c, &mine)) first = c;
  }
  ASSERT_GE(first, 0);
  std::vector<int> before;
  int child_cpus = -1;
  bool child_on_first = false;
  // In a thread of its own: the test process keeps its CPUs.
  std::thread confined([&] {
    before = lfc::rt::confine_library_threads({first});
    std::thread library([&] {
      cpu_set_t got;
      CPU_ZERO(&got);
      (void)::sched_getaffinity(0, sizeof got, &got);
      child_cpus = CPU_COUNT(&got);
      child_on_first = CPU_ISSET(first, &got);
    });
    library.join();
  });
  confined.join();
  EXPECT_EQ(static_cast<int>(before.size()), CPU_COUNT(&mine));
  EXPECT_EQ(child_cpus, 1);
  EXPECT_TRUE(child_on_first);
}

TEST(CpuList, ASetOfNoOnlineCpuIsRefusedAndChangesNothing) {
  std::vector<int> result{42};
  int cpus_after = -1;
  cpu_set_t mine;
  ASSERT_EQ(::sched_getaffinity(0, sizeof mine, &mine), 0);
  std::thread t([&] {
    result = lfc::rt::confine_library_threads({CPU_SETSIZE - 1});  // no machine has CPU 1023 online
    cpu_set_t got;
    (void)::sched_getaffinity(0, sizeof got, &got);
    cpus_after = CPU_COUNT(&got);
  });
  t.join();
  EXPECT_TRUE(result.empty());
  EXPECT_EQ(cpus_after, CPU_COUNT(&mine));
}
