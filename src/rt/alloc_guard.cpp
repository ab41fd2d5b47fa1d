// State of the allocation guard (always part of lfc::rt); the counting allocator itself is in
// alloc_hooks.cpp (lfc::rt_alloc_guard). Nothing here may allocate: it runs inside operator new.
#include "lfc/rt/alloc_guard.hpp"

#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <cstring>

namespace lfc::rt::alloc_guard {

namespace {
std::atomic<bool> g_installed{false};
std::atomic<bool> g_malloc_hooked{false};
std::atomic<bool> g_armed{false};
std::atomic<int> g_mode{static_cast<int>(OnViolation::kCount)};
std::atomic<std::uint64_t> g_allocations{0};
std::atomic<std::uint64_t> g_violations{0};
std::atomic<std::uint64_t> g_last_bytes{0};
// Plain int, constant-initialised: reading it cannot allocate (static TLS of the executable).
thread_local int t_depth = 0;

void write_stderr(const char* s) noexcept {
  std::size_t left = std::strlen(s);
  while (left > 0) {
    const ssize_t n = ::write(2, s, left);
    if (n <= 0) return;
    s += n;
    left -= static_cast<std::size_t>(n);
  }
}

void print_number(std::uint64_t v) noexcept {
  char buf[24];
  char* p = buf + sizeof buf;
  *--p = '\0';
  do {
    *--p = static_cast<char>('0' + v % 10);
    v /= 10;
  } while (v != 0 && p > buf);
  write_stderr(p);
}
}  // namespace

bool installed() noexcept { return g_installed.load(std::memory_order_acquire); }
bool malloc_hooked() noexcept { return g_malloc_hooked.load(std::memory_order_acquire); }
void arm() noexcept { g_armed.store(true, std::memory_order_release); }
void disarm() noexcept { g_armed.store(false, std::memory_order_release); }
bool armed() noexcept { return g_armed.load(std::memory_order_acquire); }

Counters counters() noexcept {
  Counters c;
  c.allocations = g_allocations.load(std::memory_order_relaxed);
  c.violations = g_violations.load(std::memory_order_relaxed);
  c.last_violation_bytes = g_last_bytes.load(std::memory_order_relaxed);
  return c;
}

void reset() noexcept {
  g_allocations.store(0, std::memory_order_relaxed);
  g_violations.store(0, std::memory_order_relaxed);
  g_last_bytes.store(0, std::memory_order_relaxed);
}

void set_on_violation(OnViolation mode) noexcept { g_mode.store(static_cast<int>(mode), std::memory_order_relaxed); }
OnViolation on_violation() noexcept { return static_cast<OnViolation>(g_mode.load(std::memory_order_relaxed)); }
int section_depth() noexcept { return t_depth; }

RtSectionGuard::RtSectionGuard() noexcept { ++t_depth; }
RtSectionGuard::~RtSectionGuard() { --t_depth; }

namespace detail {

void note_allocation(std::size_t bytes) noexcept {
  const auto mode = static_cast<OnViolation>(g_mode.load(std::memory_order_relaxed));
  if (mode == OnViolation::kOff) return;
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (!g_armed.load(std::memory_order_relaxed) || t_depth <= 0) return;
  g_violations.fetch_add(1, std::memory_order_relaxed);
  g_last_bytes.store(bytes, std::memory_order_relaxed);
  if (mode == OnViolation::kAbort) {
    write_stderr("lfc alloc guard: ");
    print_number(bytes);
    write_stderr("-byte heap allocation inside an RT section after arming (LFC_ALLOC_GUARD=abort)\n");
    std::abort();
  }
}

void mark_installed(bool hooked) noexcept {
  g_malloc_hooked.store(hooked, std::memory_order_release);
  g_installed.store(true, std::memory_order_release);
  const char* env = std::getenv("LFC_ALLOC_GUARD");
  if (env == nullptr) return;
  if (std::strcmp(env, "abort") == 0) set_on_violation(OnViolation::kAbort);
  else if (std::strcmp(env, "off") == 0) set_on_violation(OnViolation::kOff);
  else if (std::strcmp(env, "count") == 0) set_on_violation(OnViolation::kCount);
  else write_stderr("lfc alloc guard: LFC_ALLOC_GUARD must be count, abort or off; using count\n");
}

}  // namespace detail
}  // namespace lfc::rt::alloc_guard
