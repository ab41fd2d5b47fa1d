#pragma once
// lfc::rt::LatestValue<T>: the newest value of some state (a pose, a reference, a setpoint),
// written by ONE thread and read by SEVERAL, never torn.
//
// Real-time contract:
//   - write() is wait-free: it never waits for readers (a fixed number of relaxed atomic stores).
//   - read() is wait-free: at most kMaxReadAttempts bounded attempts, then it gives up and returns
//     0 with `out` untouched (the caller keeps its previous value); failed_reads() counts that.
//     A read can only fail when the writer completed about Slots writes during ONE copy of T, i.e.
//     a reader preempted for several writer periods; in steady state it succeeds first time.
//   - A returned value is never torn: it is one complete write(), and successive reads by one
//     thread never return an older version than the one before.
//   - No allocation, no syscall (except the optional Event::signal after a write), no exception.
//
// Design (docs/runtime.md "Latest-value buffer"): a ring of Slots seqlock-protected slots. The
// writer fills the slot after the newest one (odd sequence while writing, even when done) and then
// publishes its index; a reader copies the newest slot and accepts the copy only if that slot's
// sequence was even and unchanged around the copy. With several slots the writer never touches
// the slot a reader is most likely copying, so retries are rare. A classic triple buffer would be
// wait-free too but serves exactly one reader; the daemon has several readers per state.
// The payload is stored as std::atomic<uint64_t> words (release stores, acquire loads: plain moves
// on x86-64), so the optimistic copy is not a data race in the C++ memory model and
// ThreadSanitizer can check it; T must be trivially copyable.
//
// Threading: one writer thread; any number of reader threads. Non-copyable, non-movable.

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>

#include "lfc/rt/event.hpp"
#include "lfc/rt/spsc_queue.hpp"

namespace lfc::rt {

template <typename T, std::size_t Slots = 4>
class LatestValue {
  static_assert(std::is_trivially_copyable_v<T>, "LatestValue<T>: T must be trivially copyable");
  static_assert(Slots >= 2, "LatestValue needs at least two slots");

 public:
  static constexpr int kMaxReadAttempts = 8;

  /// `notify` (optional, must outlive this object) is signalled after every write(), so an
  /// event-mode thread can run on each new value. Not RT-safe (construct at start-up).
  explicit LatestValue(Event* notify = nullptr) noexcept : notify_(notify) {}
  LatestValue(const LatestValue&) = delete;
  LatestValue& operator=(const LatestValue&) = delete;
  LatestValue(LatestValue&&) = delete;
  LatestValue& operator=(LatestValue&&) = delete;
  ~LatestValue() = default;

  /// Writer thread only. Publishes `value` as the newest; then signals the Event if any.
  /// RT-safe, wait-free.
  void write(const T& value) noexcept {
    const std::uint64_t version = ++writes_;
    Slot& s = slots_[version % Slots];
    std::array<std::uint64_t, kWords> words{};
    std::memcpy(words.data(), &value, sizeof(T));
    const std::uint64_t seq = s.seq.load(std::memory_order_relaxed);
    s.seq.store(seq + 1, std::memory_order_relaxed);  // odd: slot being written
    // Release stores: a reader whose acquire load sees any new word also sees the odd sequence.
    // (Used instead of a release fence, which ThreadSanitizer cannot model; free on x86-64.)
    s.version.store(version, std::memory_order_release);
    for (std::size_t i = 0; i < kWords; ++i) s.words[i].store(words[i], std::memory_order_release);
    s.seq.store(seq + 2, std::memory_order_release);  // even: complete
    latest_.store(version, std::memory_order_release);
    if (notify_ != nullptr) notify_->signal();
  }

  /// Any thread. Copies the newest complete value into `out` and returns its version (the number
  /// of the write() that produced it, starting at 1). Returns 0 and leaves `out` untouched when
  /// nothing was written yet or the bounded attempts were exhausted (see failed_reads()).
  /// RT-safe, wait-free.
  [[nodiscard]] std::uint64_t read(T& out) const noexcept {
    for (int attempt = 0; attempt < kMaxReadAttempts; ++attempt) {
      const std::uint64_t newest = latest_.load(std::memory_order_acquire);
      if (newest == 0) return 0;
      const Slot& s = slots_[newest % Slots];
      const std::uint64_t seq_before = s.seq.load(std::memory_order_acquire);
      if ((seq_before & 1U) != 0) continue;
      std::array<std::uint64_t, kWords> words{};
      // Acquire loads keep the re-check of the sequence below after every data load.
      const std::uint64_t version = s.version.load(std::memory_order_acquire);
      for (std::size_t i = 0; i < kWords; ++i) words[i] = s.words[i].load(std::memory_order_acquire);
      if (s.seq.load(std::memory_order_relaxed) != seq_before) continue;
      // The writer lapped the ring while this reader was preempted: the slot holds a newer write
      // than `newest`, possibly one whose latest_ store is not visible yet. Accepting it would let
      // the next read (which follows latest_) return an older version, so take only `newest`.
      if (version != newest) continue;
      std::memcpy(static_cast<void*>(&out), words.data(), sizeof(T));
      return version;
    }
    failed_reads_.fetch_add(1, std::memory_order_relaxed);
    return 0;
  }

  /// Version of the newest write (0 before the first); a reader compares it with the version it
  /// last read to know whether something new arrived. Any thread; RT-safe.
  [[nodiscard]] std::uint64_t version() const noexcept { return latest_.load(std::memory_order_acquire); }
  /// read() calls that gave up after kMaxReadAttempts. Any thread; RT-safe.
  [[nodiscard]] std::uint64_t failed_reads() const noexcept {
    return failed_reads_.load(std::memory_order_relaxed);
  }

 private:
  static constexpr std::size_t kWords = (sizeof(T) + sizeof(std::uint64_t) - 1) / sizeof(std::uint64_t);

  // One slot per cache-line group so readers of one slot do not share lines with the slot being
  // written.
  struct alignas(kCacheLine) Slot {
    std::atomic<std::uint64_t> seq{0};
    std::atomic<std::uint64_t> version{0};
    std::array<std::atomic<std::uint64_t>, kWords> words{};
  };

  alignas(kCacheLine) std::array<Slot, Slots> slots_{};
  alignas(kCacheLine) std::atomic<std::uint64_t> latest_{0};
  std::uint64_t writes_ = 0;  // writer-private
  Event* notify_ = nullptr;
  alignas(kCacheLine) mutable std::atomic<std::uint64_t> failed_reads_{0};
};

}  // namespace lfc::rt
