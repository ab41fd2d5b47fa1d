#include "lfc/rt/thread.hpp"

#include <alloca.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <time.h>

#include <spdlog/spdlog.h>

#include <cerrno>
#include <climits>
#include <cmath>
#include <condition_variable>
#include <cstring>
#include <mutex>
#include <stdexcept>
#include <system_error>

#include "lfc/common/clock.hpp"
#include "lfc/rt/alloc_guard.hpp"

namespace lfc::rt {

// ---------------------------------------------------------------------------------------------
// Process-wide privilege state: one warning per kind, whatever the number of threads.

namespace {

struct PrivilegeState {
  std::mutex mutex;
  RtPrivilegeReport report;
  bool mlock_tried = false;
};

PrivilegeState& privileges() {
  static PrivilegeState state;
  return state;
}

std::string rlimit_text(int resource) {
  rlimit lim{};
  if (::getrlimit(resource, &lim) != 0) return "unknown";
  if (lim.rlim_cur == RLIM_INFINITY) return "unlimited";
  return std::to_string(lim.rlim_cur);
}

void warn_once(bool RtPrivilegeReport::*flag, const std::string& text) {
  auto& st = privileges();
  {
    const std::lock_guard lock(st.mutex);
    if (st.report.*flag) return;
    st.report.*flag = true;
    st.report.warnings.push_back(text);
  }
  spdlog::warn("{}", text);
}

std::string cpu_list(const std::vector<int>& cpus) {
  std::string out;
  // Appended, not `"," + std::to_string(c)`: GCC 12 at -O3 reports a false -Wrestrict on that
  // operator+ (GCC bug 105329).
  for (const int c : cpus) {
    if (!out.empty()) out += ',';
    out += std::to_string(c);
  }
  return out;
}

void sleep_until(std::int64_t t_ns) noexcept {
  const timespec ts{static_cast<time_t>(t_ns / 1'000'000'000), static_cast<long>(t_ns % 1'000'000'000)};
  while (::clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

// Touches `bytes` of this thread's stack below the caller's frame so that the pages are
// resident (and, after mlockall(MCL_FUTURE), locked) before the first cycle.
// Never touches closer than 32 KiB to the end of the stack: the thread's TLS (large under
// sanitizers) lives in the same mapping and reduces what is left of stack_kib.
[[gnu::noinline]] void prefault_stack(std::size_t bytes) noexcept {
  pthread_attr_t attr;
  if (::pthread_getattr_np(::pthread_self(), &attr) == 0) {
    void* stack_lo = nullptr;
    std::size_t stack_size = 0;
    ::pthread_attr_getstack(&attr, &stack_lo, &stack_size);
    ::pthread_attr_destroy(&attr);
    const volatile char here = 0;
    const auto sp = reinterpret_cast<std::uintptr_t>(&here);
    const auto lo = reinterpret_cast<std::uintptr_t>(stack_lo);
    const std::size_t margin = 32 * 1024;
    const std::size_t free_bytes = sp > lo + margin ? sp - lo - margin : 0;
    if (bytes > free_bytes) bytes = free_bytes;
  }
  if (bytes == 0) return;
  auto* area = static_cast<volatile unsigned char*>(alloca(bytes));
  for (std::size_t i = 0; i < bytes; i += 4096) area[i] = 0;
  area[bytes - 1] = 0;
}

}  // namespace

RtPrivilegeReport rt_privilege_report() {
  auto& st = privileges();
  const std::lock_guard lock(st.mutex);
  return st.report;
}

bool set_default_thread_stack(std::size_t bytes) {
  pthread_attr_t attr;
  if (pthread_attr_init(&attr) != 0) return false;
  const bool ok = pthread_attr_setstacksize(&attr, bytes) == 0 && pthread_setattr_default_np(&attr) == 0;
  pthread_attr_destroy(&attr);
  return ok;
}

bool lock_process_memory() {
  auto& st = privileges();
  {
    const std::lock_guard lock(st.mutex);
    if (st.mlock_tried) return st.report.memory_locked;
    st.mlock_tried = true;
  }
  if (::mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
    const std::lock_guard lock(st.mutex);
    st.report.memory_locked = true;
    return true;
  }
  const int err = errno;
  warn_once(&RtPrivilegeReport::mlock_failed,
            std::string("rt: mlockall(MCL_CURRENT|MCL_FUTURE) failed (") + std::strerror(err) +
                "): the process lacks CAP_IPC_LOCK and RLIMIT_MEMLOCK (" + rlimit_text(RLIMIT_MEMLOCK) +
                " bytes) is too small; memory stays unlocked and page faults can stall RT threads. Grant "
                "CAP_IPC_LOCK or raise RLIMIT_MEMLOCK (systemd: LimitMEMLOCK=infinity).");
  return false;
}

// ---------------------------------------------------------------------------------------------
// ThreadConfig

namespace {
constexpr double kNsPerUs = 1000.0;  // the *_us keys fill the *_ns members
}  // namespace

const std::array<config::IntegerKey<ThreadConfig>, 9>& ThreadConfig::integer_keys() {
  using config::integer_key;
  using config::Presence;
  using config::Range;
  static const std::array<config::IntegerKey<ThreadConfig>, 9> keys{{
      integer_key<&ThreadConfig::priority>("priority", Range{0, 99}),
      integer_key<&ThreadConfig::period_ns>("period_us", Range{1, 10'000'000}, kNsPerUs, Presence::kRequired),
      integer_key<&ThreadConfig::deadline_ns>("deadline_us", Range{0, 10'000'000}, kNsPerUs),
      integer_key<&ThreadConfig::event_timeout_ns>("event_timeout_us", Range{0, 60'000'000}, kNsPerUs),
      integer_key<&ThreadConfig::stack_kib>("stack_kib", Range{64, 65536}),
      integer_key<&ThreadConfig::prefault_kib>("prefault_kib", Range{0, 65536}),
      integer_key<&ThreadConfig::miss_fault_after>("miss_fault_after", Range{1, 1'000'000}),
      integer_key<&ThreadConfig::miss_clear_after>("miss_clear_after", Range{1, 1'000'000}),
      integer_key<&ThreadConfig::input_max_age_ns>("input_max_age_us", Range{0, 60'000'000}, kNsPerUs),
  }};
  return keys;
}

void ThreadConfig::validate() const {
  const auto bad = [this](const std::string& field, const std::string& value, const std::string& allowed) {
    throw std::invalid_argument("rt thread '" + name + "': " + field + " = " + value + " is invalid (" + allowed +
                                ")");
  };
  if (name.empty() || name.size() > 15) bad("name", "'" + name + "'", "1 to 15 characters");
  try {
    config::check_numbers(*this, integer_keys());
  } catch (const config::KeyError& e) {
    throw std::invalid_argument("rt thread '" + name + "': " + e.what());
  }
  for (const int c : cpus) {
    if (c < 0 || c >= CPU_SETSIZE) bad("cpus", std::to_string(c), "0.." + std::to_string(CPU_SETSIZE - 1));
  }
  // The rules between keys.
  if (deadline_ns > period_ns) {
    bad("deadline_us", config::format_number(static_cast<double>(deadline_ns) / kNsPerUs), "must not exceed period_us");
  }
  if (prefault_kib + 64 > stack_kib)
    bad("prefault_kib", std::to_string(prefault_kib), "must be <= stack_kib - 64 = " + std::to_string(stack_kib - 64));
  monitor_config().validate();
}

MonitorConfig ThreadConfig::monitor_config() const {
  MonitorConfig m;
  m.name = name;
  m.period_ns = period_ns;
  m.deadline_ns = deadline_ns;
  m.miss_fault_after = miss_fault_after;
  m.miss_clear_after = miss_clear_after;
  m.input_max_age_ns = input_max_age_ns;
  m.stall_after_ns = 5 * period_ns + (mode == RunMode::kEvent ? effective_event_timeout_ns() : 0);
  return m;
}

std::vector<int> cpus_from_section(const config::Section& s, const std::string& key) {
  std::vector<int> cpus;
  if (!s.has(key)) return cpus;
  for (const double cpu : s.number_list(key, 0, config::Range{0, CPU_SETSIZE - 1})) {
    if (cpu != std::floor(cpu)) throw s.error(key, "CPU numbers must be integers");
    cpus.push_back(static_cast<int>(cpu));
  }
  return cpus;
}

std::vector<int> confine_library_threads(const std::vector<int>& cpus) {
  cpu_set_t before;
  CPU_ZERO(&before);
  std::vector<int> every;
  if (::sched_getaffinity(0, sizeof before, &before) == 0) {
    for (int c = 0; c < CPU_SETSIZE; ++c) {
      if (CPU_ISSET(static_cast<std::size_t>(c), &before)) every.push_back(c);
    }
  }
  cpu_set_t set;
  CPU_ZERO(&set);
  for (const int c : cpus) CPU_SET(static_cast<std::size_t>(c), &set);
  if (every.empty() || ::sched_setaffinity(0, sizeof set, &set) != 0) {
    const int err = every.empty() ? EINVAL : errno;
    warn_once(&RtPrivilegeReport::affinity_failed,
              "rt: CPU affinity {" + cpu_list(cpus) + "} for the library threads rejected (" + std::strerror(err) +
                  "): those CPUs are not online or not in this process's cpuset; they run on any CPU.");
    return {};
  }
  return every;
}

ThreadConfig ThreadConfig::from_section(const config::Section& s) {
  using config::Range;
  ThreadConfig c;
  c.name = s.text("name");
  if (c.name.empty() || c.name.size() > 15)
    throw s.error("name", "'" + c.name + "' must be 1 to 15 characters (the kernel's thread-name limit)");
  c.cpus = cpus_from_section(s, "cpus");
  c.mode = s.choice("mode", "periodic", {"periodic", "event"}) == "event" ? RunMode::kEvent : RunMode::kPeriodic;
  c.lock_memory = s.boolean("lock_memory", true);
  config::read_numbers(s, c, integer_keys());
  if (c.deadline_ns > c.period_ns) throw s.error("deadline_us", "must not exceed period_us");
  if (c.prefault_kib + 64 > c.stack_kib) throw s.error("prefault_kib", "must be at most stack_kib - 64");
  s.finish();
  c.validate();
  return c;
}

// ---------------------------------------------------------------------------------------------
// RtThread

struct RtThread::Setup {
  std::mutex mutex;
  std::condition_variable cv;
  bool done = false;
  int fifo_error = 0;
  int affinity_error = 0;
};

RtThread::RtThread(ThreadConfig config, CycleBody body, Event* wake, const Clock& monitor_clock)
    : config_(std::move(config)),
      body_(std::move(body)),
      wake_(wake),
      monitor_((config_.validate(), config_.monitor_config()), monitor_clock) {
  if (!body_) throw std::invalid_argument("rt thread '" + config_.name + "': empty cycle body");
  if (config_.mode == RunMode::kEvent && wake_ == nullptr)
    throw std::invalid_argument("rt thread '" + config_.name + "': event mode needs an Event to wait on");
}

RtThread::RtThread(ThreadConfig config, WaitingBody body, const Clock& monitor_clock)
    : config_(std::move(config)),
      waiting_(std::move(body)),
      wake_(nullptr),
      monitor_((config_.validate(), config_.monitor_config()), monitor_clock) {
  if (!waiting_.cycle || !waiting_.unblock)
    throw std::invalid_argument("rt thread '" + config_.name + "': a waiting body needs cycle and unblock");
  if (config_.mode != RunMode::kEvent)
    throw std::invalid_argument("rt thread '" + config_.name + "': a body that waits for its input needs mode event");
}

RtThread::~RtThread() { stop(); }

void RtThread::start() {
  if (started_) throw std::logic_error("rt thread '" + config_.name + "': start() called twice");
  if (config_.lock_memory) lock_process_memory();

  pthread_attr_t attr;
  pthread_attr_init(&attr);
  pthread_attr_setstacksize(&attr, config_.stack_kib * 1024);
  Setup setup;
  setup_ = &setup;
  const int err = ::pthread_create(&thread_, &attr, &RtThread::entry, this);
  pthread_attr_destroy(&attr);
  if (err != 0) {
    setup_ = nullptr;
    throw std::system_error(err, std::generic_category(), "rt thread '" + config_.name + "': pthread_create");
  }
  started_ = true;
  {
    std::unique_lock lock(setup.mutex);
    setup.cv.wait(lock, [&] { return setup.done; });
  }
  setup_ = nullptr;

  got_fifo_ = config_.priority > 0 && setup.fifo_error == 0;
  got_affinity_ = !config_.cpus.empty() && setup.affinity_error == 0;
  if (setup.fifo_error != 0) {
    warn_once(&RtPrivilegeReport::fifo_refused,
              "rt: SCHED_FIFO priority " + std::to_string(config_.priority) + " for thread '" + config_.name +
                  "' refused (" + std::strerror(setup.fifo_error) +
                  "): the process lacks CAP_SYS_NICE and RLIMIT_RTPRIO (" + rlimit_text(RLIMIT_RTPRIO) +
                  ") is below the priority; RT threads run SCHED_OTHER without latency guarantees. Grant "
                  "CAP_SYS_NICE or raise RLIMIT_RTPRIO (systemd: LimitRTPRIO=99).");
  }
  if (setup.affinity_error != 0) {
    warn_once(&RtPrivilegeReport::affinity_failed,
              "rt: CPU affinity {" + cpu_list(config_.cpus) + "} for thread '" + config_.name + "' rejected (" +
                  std::strerror(setup.affinity_error) +
                  "): those CPUs are not online or not in this process's cpuset; the thread runs on any CPU.");
  }
}

void RtThread::stop() noexcept {
  if (!started_ || joined_) return;
  stop_.store(true, std::memory_order_release);
  if (waiting_.unblock) waiting_.unblock();
  if (config_.mode == RunMode::kEvent && wake_ != nullptr) wake_->signal();
  ::pthread_join(thread_, nullptr);
  joined_ = true;
}

void* RtThread::entry(void* self) noexcept {
  auto* t = static_cast<RtThread*>(self);
  t->setup_on_thread(*t->setup_);  // after this, setup_ belongs to start() again
  if (t->waiting_.cycle) {
    t->run_waiting();
  } else if (t->config_.mode == RunMode::kPeriodic) {
    t->run_periodic();
  } else {
    t->run_event();
  }
  return nullptr;
}

void RtThread::setup_on_thread(Setup& setup) noexcept {
  ::pthread_setname_np(::pthread_self(), config_.name.c_str());
  int fifo_error = 0;
  if (config_.priority > 0) {
    const sched_param sp{config_.priority};
    fifo_error = ::pthread_setschedparam(::pthread_self(), SCHED_FIFO, &sp);
  }
  int affinity_error = 0;
  if (!config_.cpus.empty()) {
    cpu_set_t set;
    CPU_ZERO(&set);
    for (const int c : config_.cpus) CPU_SET(static_cast<std::size_t>(c), &set);
    affinity_error = ::pthread_setaffinity_np(::pthread_self(), sizeof set, &set);
  }
  prefault_stack(config_.prefault_kib * 1024);
  const std::lock_guard lock(setup.mutex);
  setup.fifo_error = fifo_error;
  setup.affinity_error = affinity_error;
  setup.done = true;
  setup.cv.notify_one();
}

void RtThread::finish_cycle(CycleContext& ctx, std::uint64_t skipped) noexcept {
  CycleSample sample;
  sample.planned_ns = ctx.planned_ns;
  sample.woke_ns = ctx.woke_ns;
  sample.end_ns = mono_now_ns();
  sample.input_stamp_ns = ctx.input_stamp_ns;
  sample.skipped_periods = skipped;
  sample.event_timeout = ctx.event_timeout;
  monitor_.record(sample);
}

void RtThread::run_periodic() noexcept {
  const alloc_guard::RtSectionGuard rt_section;
  const std::int64_t period = config_.period_ns;
  std::int64_t planned = mono_now_ns() + period;
  CycleContext ctx;
  for (std::uint64_t index = 0; !stop_.load(std::memory_order_acquire); ++index) {
    sleep_until(planned);
    if (stop_.load(std::memory_order_acquire)) break;
    ctx = CycleContext{};
    ctx.index = index;
    ctx.planned_ns = planned;
    ctx.woke_ns = mono_now_ns();
    body_(ctx);
    // Next release on the same grid; releases already in the past are skipped, not run late.
    const std::int64_t late = mono_now_ns() - planned;
    const std::uint64_t skipped = late >= period ? static_cast<std::uint64_t>(late / period) : 0;
    finish_cycle(ctx, skipped);
    planned += static_cast<std::int64_t>(skipped + 1) * period;
  }
}

void RtThread::run_event() noexcept {
  const alloc_guard::RtSectionGuard rt_section;
  const std::int64_t timeout = config_.effective_event_timeout_ns();
  CycleContext ctx;
  for (std::uint64_t index = 0; !stop_.load(std::memory_order_acquire); ++index) {
    const std::int64_t wait_start = mono_now_ns();
    const WaitResult r = wake_->wait_for(timeout, wait_start);
    // A broken eventfd must not turn into a busy loop: behave as if the wait timed out.
    if (r == WaitResult::kError) sleep_until(wait_start + timeout);
    if (stop_.load(std::memory_order_acquire)) break;
    ctx = CycleContext{};
    ctx.index = index;
    ctx.woke_ns = mono_now_ns();
    ctx.event_timeout = r != WaitResult::kSignaled;
    const std::int64_t signal_ns = wake_->last_signal_ns();
    // Latency is measured from the signal when it happened during this wait, else from the wait
    // start (a signal that was already pending) or from the timeout expiry.
    if (r == WaitResult::kSignaled) {
      ctx.planned_ns = signal_ns >= wait_start ? signal_ns : wait_start;
    } else {
      ctx.planned_ns = wait_start + timeout;
    }
    body_(ctx);
    finish_cycle(ctx, 0);
  }
}

void RtThread::run_waiting() noexcept {
  const alloc_guard::RtSectionGuard rt_section;
  const std::int64_t timeout = config_.effective_event_timeout_ns();
  CycleContext ctx;
  for (std::uint64_t index = 0; !stop_.load(std::memory_order_acquire); ++index) {
    ctx = CycleContext{};
    ctx.index = index;
    waiting_.cycle(ctx, timeout);
    if (stop_.load(std::memory_order_acquire)) break;  // woken by stop(): not a cycle
    finish_cycle(ctx, 0);
  }
}

}  // namespace lfc::rt
