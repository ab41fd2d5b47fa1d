#pragma once
// lfc::rt::LatencyHistogram: an allocation-free, log-linear histogram of durations in ns.
//
// Buckets: values 0..15 ns exactly, then 16 sub-buckets per power of two up to 2^41 ns (about
// 36 min; larger values land in the last bucket). A bucket is at most 1/16 of its lower bound
// wide, so a percentile read from it is within 6.25 % of the true value; max() is exact.
// 608 buckets of 8 bytes, all inside the object: no memory is taken after construction.
//
// Threading: ONE writer thread calls record() (the RT thread that owns the histogram); any
// thread may call summary()/count()/max() concurrently. The writer uses relaxed loads and stores
// only (no read-modify-write, no lock), so readers never slow it down beyond cache traffic.
// A summary taken while the writer runs may miss the sample being recorded: it is a consistent
// enough picture for telemetry, not an exact cut.

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>

namespace lfc::rt {

/// Percentiles and extremes of a histogram, in ns. All zero when count == 0.
struct HistogramSummary {
  std::uint64_t count = 0;
  std::int64_t p50_ns = 0;
  std::int64_t p99_ns = 0;
  std::int64_t p999_ns = 0;
  std::int64_t max_ns = 0;
  std::int64_t mean_ns = 0;
};

class LatencyHistogram {
 public:
  static constexpr int kSubBits = 4;
  static constexpr std::size_t kSubBuckets = std::size_t{1} << kSubBits;
  static constexpr int kMaxExponent = 40;
  static constexpr std::size_t kBuckets = kSubBuckets + (kMaxExponent - kSubBits + 1) * kSubBuckets;

  LatencyHistogram() = default;
  LatencyHistogram(const LatencyHistogram&) = delete;
  LatencyHistogram& operator=(const LatencyHistogram&) = delete;
  LatencyHistogram(LatencyHistogram&&) = delete;
  LatencyHistogram& operator=(LatencyHistogram&&) = delete;
  ~LatencyHistogram() = default;

  /// Writer thread only. Negative values count as 0. RT-safe: wait-free, no allocation.
  void record(std::int64_t value_ns) noexcept {
    const std::uint64_t v = value_ns < 0 ? 0 : static_cast<std::uint64_t>(value_ns);
    auto& b = buckets_[bucket_of(v)];
    b.store(b.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
    sum_.store(sum_.load(std::memory_order_relaxed) + v, std::memory_order_relaxed);
    if (v > max_.load(std::memory_order_relaxed)) max_.store(v, std::memory_order_relaxed);
    count_.store(count_.load(std::memory_order_relaxed) + 1, std::memory_order_release);
  }

  /// Any thread. p50/p99/p99.9 are bucket upper bounds (capped at max). RT-safe (no allocation;
  /// copies the buckets onto the stack, about 5 KiB), but meant for the telemetry thread.
  [[nodiscard]] HistogramSummary summary() const noexcept;
  /// Any thread. The value at quantile q in [0, 1] (bucket upper bound, capped at max).
  [[nodiscard]] std::int64_t quantile(double q) const noexcept;
  [[nodiscard]] std::uint64_t count() const noexcept { return count_.load(std::memory_order_acquire); }
  [[nodiscard]] std::int64_t max() const noexcept {
    return static_cast<std::int64_t>(max_.load(std::memory_order_relaxed));
  }
  /// Writer thread only (or when the writer is stopped): forget every sample.
  void reset() noexcept;

  /// Bucket index of a value, and the largest value a bucket holds (exposed for tests).
  [[nodiscard]] static std::size_t bucket_of(std::uint64_t value) noexcept;
  [[nodiscard]] static std::uint64_t bucket_upper(std::size_t index) noexcept;

 private:
  using Counts = std::array<std::uint64_t, kBuckets>;
  std::uint64_t copy_counts(Counts& out) const noexcept;
  [[nodiscard]] std::int64_t quantile_of(const Counts& counts, std::uint64_t total, double q) const noexcept;

  std::array<std::atomic<std::uint64_t>, kBuckets> buckets_{};
  std::atomic<std::uint64_t> count_{0};
  std::atomic<std::uint64_t> sum_{0};
  std::atomic<std::uint64_t> max_{0};
};

}  // namespace lfc::rt
