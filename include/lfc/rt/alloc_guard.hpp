#pragma once
// lfc::rt::alloc_guard: detects heap allocation inside real-time sections after start-up.
//
// Two parts:
//   - in lfc::rt (always linked): the RtSectionGuard marker, the armed flag and the counters.
//     Marking costs two thread-local increments, so RT loops are marked unconditionally
//     (RtThread marks its whole loop).
//   - lfc::rt_alloc_guard (an object library, link it into a test or the daemon binary only): it
//     replaces the global operator new/delete and, outside sanitizer builds, interposes malloc,
//     calloc, realloc, aligned_alloc, posix_memalign and memalign (forwarding to glibc's
//     __libc_* entry points). Every allocation is counted; one made on a thread inside an
//     RtSectionGuard while the guard is armed is a violation.
// Without lfc::rt_alloc_guard linked in, installed() is false and nothing is counted. Link it
// directly into the executable (target_link_libraries(exe PRIVATE lfc::rt_alloc_guard)): an
// object library's code goes into the target that links it, not into that target's users.
//
// Use: start every component (allocations allowed), then arm(); run; at the end assert
// counters().violations == 0. The environment variable LFC_ALLOC_GUARD, read when the binary
// starts, selects what a violation does: "count" (default), "abort" (print the size to stderr
// and abort(), for a stack trace in gdb or a core), or "off" (count nothing).
// Under ASan/TSan only operator new/delete are replaced (the sanitizers own malloc), so
// malloc_hooked() is false there and plain malloc() calls go uncounted.
//
// Threading: everything here is lock-free and callable from any thread; RtSectionGuard is
// RT-safe. Deallocation is never a violation (freeing start-up memory at shutdown is fine).

#include <cstddef>
#include <cstdint>

namespace lfc::rt::alloc_guard {

enum class OnViolation { kCount, kAbort, kOff };

struct Counters {
  std::uint64_t allocations = 0;  // every counted allocation since the program started
  std::uint64_t violations = 0;   // allocations inside an RtSectionGuard while armed
  std::uint64_t last_violation_bytes = 0;
};

/// The counting allocator of lfc::rt_alloc_guard is linked into this binary.
[[nodiscard]] bool installed() noexcept;
/// malloc and friends are counted too (false in sanitizer builds and when not installed).
[[nodiscard]] bool malloc_hooked() noexcept;
/// From now on, allocations inside RtSectionGuards are violations. RT-safe.
void arm() noexcept;
void disarm() noexcept;
[[nodiscard]] bool armed() noexcept;
[[nodiscard]] Counters counters() noexcept;
/// Zeroes the counters (tests). RT-safe.
void reset() noexcept;
/// Overrides the LFC_ALLOC_GUARD setting. RT-safe.
void set_on_violation(OnViolation mode) noexcept;
[[nodiscard]] OnViolation on_violation() noexcept;
/// Depth of RtSectionGuard nesting on the calling thread. RT-safe.
[[nodiscard]] int section_depth() noexcept;

/// Marks the enclosing scope as a real-time section of the calling thread. Nestable. RT-safe.
class RtSectionGuard {
 public:
  RtSectionGuard() noexcept;
  ~RtSectionGuard();
  RtSectionGuard(const RtSectionGuard&) = delete;
  RtSectionGuard& operator=(const RtSectionGuard&) = delete;
  RtSectionGuard(RtSectionGuard&&) = delete;
  RtSectionGuard& operator=(RtSectionGuard&&) = delete;
};

namespace detail {
/// Called by the counting allocator on every allocation. Must not allocate.
void note_allocation(std::size_t bytes) noexcept;
/// Called once by the counting allocator's static initializer.
void mark_installed(bool malloc_hooked) noexcept;
}  // namespace detail

}  // namespace lfc::rt::alloc_guard
