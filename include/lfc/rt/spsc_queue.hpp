#pragma once
// lfc::rt::SpscQueue<T, Capacity>: a bounded single-producer single-consumer FIFO.
//
// Real-time contract:
//   - try_push / try_pop / front / pop / size / empty are RT-safe: wait-free, no allocation, no
//     system call, no exception (given T's move/copy are noexcept, which is static_asserted).
//   - A full queue never blocks the producer: try_push returns false and counts the drop
//     (dropped(), readable from any thread).
//   - Storage lives inside the object (an array of Capacity slots), so memory is taken once, when
//     the queue is constructed; construct it at start-up (static storage or a heap object made
//     before the threads start).
// Threading: exactly one producer thread calls try_push, exactly one consumer thread calls
// front/pop/try_pop. size()/empty()/dropped() may be read from any thread (approximate while the
// other side runs).
// Non-copyable and non-movable: the two threads hold references to it.
//
// Why not Boost.Lockfree spsc_queue: see docs/runtime.md ("SPSC queue"). In short, it is equally
// fast here, but drop counting and the static_asserted noexcept contract are part of this type,
// and the RT headers stay free of Boost.

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <new>
#include <optional>
#include <type_traits>
#include <utility>

namespace lfc::rt {

/// Cache-line size used to keep the producer's and the consumer's data apart. 64 bytes on the
/// x86-64 and ARMv8 cores we run on; a fixed value keeps the layout identical across compilers
/// (std::hardware_destructive_interference_size warns under GCC for ABI reasons).
inline constexpr std::size_t kCacheLine = 64;

template <typename T, std::size_t Capacity>
class SpscQueue {
  static_assert(Capacity >= 2 && (Capacity & (Capacity - 1)) == 0,
                "SpscQueue capacity must be a power of two (index wrap is a mask)");
  static_assert(std::is_nothrow_destructible_v<T>, "SpscQueue: T's destructor must be noexcept");
  static_assert(std::is_nothrow_move_constructible_v<T>,
                "SpscQueue: T's move constructor must be noexcept (RT code cannot throw)");
  static_assert(std::is_nothrow_move_assignable_v<T>, "SpscQueue: T's move assignment must be noexcept");
  static_assert(std::is_default_constructible_v<T>, "SpscQueue: slots are default-constructed up front");

 public:
  SpscQueue() = default;
  SpscQueue(const SpscQueue&) = delete;
  SpscQueue& operator=(const SpscQueue&) = delete;
  SpscQueue(SpscQueue&&) = delete;
  SpscQueue& operator=(SpscQueue&&) = delete;
  ~SpscQueue() = default;

  /// Producer. Copies or moves `value` in; returns false (and counts a drop) when the queue is
  /// full. RT-safe, wait-free.
  bool try_push(const T& value) noexcept(std::is_nothrow_copy_assignable_v<T>) { return push_impl(value); }
  bool try_push(T&& value) noexcept { return push_impl(std::move(value)); }

  /// Producer, in place (a large T filled where it will be read, no copy): the next free slot,
  /// or nullptr when the queue is full (a drop counted). Fill it, then commit(); a slot claimed
  /// and not committed is simply claimed again by the next try_claim(). Its old contents are
  /// whatever was consumed from it last. RT-safe, wait-free.
  [[nodiscard]] T* try_claim() noexcept {
    const std::uint64_t head = head_.load(std::memory_order_relaxed);
    if (!has_room(head)) return nullptr;
    return &slots_[head & kMask];
  }
  /// Producer: hands the slot of the last try_claim() that returned non-null to the consumer.
  /// RT-safe, wait-free.
  void commit() noexcept { head_.store(head_.load(std::memory_order_relaxed) + 1, std::memory_order_release); }

  /// Consumer. The oldest element, or nullptr when empty. Valid until pop(). RT-safe, wait-free.
  [[nodiscard]] T* front() noexcept {
    const std::uint64_t tail = tail_.load(std::memory_order_relaxed);
    if (tail == head_cache_) {
      head_cache_ = head_.load(std::memory_order_acquire);
      if (tail == head_cache_) return nullptr;
    }
    return &slots_[tail & kMask];
  }

  /// Consumer. Removes the oldest element; must follow a front() that returned non-null.
  /// RT-safe, wait-free.
  void pop() noexcept {
    const std::uint64_t tail = tail_.load(std::memory_order_relaxed);
    tail_.store(tail + 1, std::memory_order_release);
  }

  /// Consumer. Moves the oldest element into `out`; false when empty. RT-safe, wait-free.
  bool try_pop(T& out) noexcept {
    T* f = front();
    if (f == nullptr) return false;
    out = std::move(*f);
    pop();
    return true;
  }

  /// Elements currently queued (exact from either owner thread about its own side, approximate
  /// from elsewhere). RT-safe.
  [[nodiscard]] std::size_t size() const noexcept {
    const std::uint64_t tail = tail_.load(std::memory_order_acquire);
    const std::uint64_t head = head_.load(std::memory_order_acquire);
    return head >= tail ? static_cast<std::size_t>(head - tail) : 0;
  }
  [[nodiscard]] bool empty() const noexcept { return size() == 0; }
  [[nodiscard]] static constexpr std::size_t capacity() noexcept { return Capacity; }
  /// try_push calls refused because the queue was full, since construction. Any thread; RT-safe.
  [[nodiscard]] std::uint64_t dropped() const noexcept { return dropped_.load(std::memory_order_relaxed); }
  /// Elements ever pushed successfully. Any thread; RT-safe.
  [[nodiscard]] std::uint64_t pushed() const noexcept { return head_.load(std::memory_order_relaxed); }

 private:
  static constexpr std::uint64_t kMask = Capacity - 1;

  // Producer: whether slot `head` is free; counts a drop when it is not.
  bool has_room(std::uint64_t head) noexcept {
    if (head - tail_cache_ == Capacity) {
      // Looks full with the cached consumer index: refresh it (one cross-core read, only here).
      tail_cache_ = tail_.load(std::memory_order_acquire);
      if (head - tail_cache_ == Capacity) {
        dropped_.fetch_add(1, std::memory_order_relaxed);
        return false;
      }
    }
    return true;
  }

  template <typename U>
  bool push_impl(U&& value) noexcept(std::is_nothrow_assignable_v<T&, U&&>) {
    const std::uint64_t head = head_.load(std::memory_order_relaxed);
    if (!has_room(head)) return false;
    slots_[head & kMask] = std::forward<U>(value);
    head_.store(head + 1, std::memory_order_release);
    return true;
  }

  // Layout, one group per cache line: the producer writes head_ and reads tail_cache_; the
  // consumer writes tail_ and reads head_cache_. If head_ and tail_ shared a line, every push
  // would invalidate the consumer's copy of the line and every pop the producer's ("false
  // sharing"), costing a cross-core transfer per operation. Each side also caches the other's
  // index and re-reads the real one only when the queue looks full/empty, so in steady state a
  // push or pop touches one foreign cache line at most once per wrap instead of every time.
  // 64-bit indices never wrap in practice (584 years at 1 GHz), so full is head - tail == N.
  alignas(kCacheLine) std::atomic<std::uint64_t> head_{0};
  std::uint64_t tail_cache_ = 0;                       // producer-private
  std::atomic<std::uint64_t> dropped_{0};              // producer writes, anyone reads
  alignas(kCacheLine) std::atomic<std::uint64_t> tail_{0};
  std::uint64_t head_cache_ = 0;                       // consumer-private
  alignas(kCacheLine) std::array<T, Capacity> slots_{};
  // Padding so the next object in memory does not share the last slot's line.
  [[maybe_unused]] char pad_[kCacheLine]{};
};

}  // namespace lfc::rt
