#pragma once
// lfc::bench::UsHistogram: a latency histogram with 1 us buckets, the resolution and the bucket
// rule of cyclictest's -h output, so the bench's own loops and cyclictest are summarised by the
// same arithmetic (a value v ns lands in bucket floor(v / 1000); values above the limit are
// counted as overflows and still move max).
//
// Memory: the buckets are allocated in the constructor; add() never allocates, so it may be
// called from a real-time loop (one writer; read only after the writer has stopped).

#include <cstdint>
#include <string>
#include <vector>

namespace lfc::bench {

/// p50/p99/p99.9/max in us; count == 0 means "no sample" (all figures 0).
struct Percentiles {
  std::uint64_t count = 0;
  std::uint64_t overflows = 0;  // samples above the histogram's limit
  double p50_us = 0.0;
  double p99_us = 0.0;
  double p999_us = 0.0;
  double max_us = 0.0;
  double mean_us = 0.0;

  /// Whether the quantile q (0.999 for p99.9) rests on at least `beyond` samples above it: with
  /// fewer it is one or two worst samples under another name. RT-safe.
  [[nodiscard]] bool resolves(double q, double beyond = 10.0) const noexcept {
    return static_cast<double>(count) * (1.0 - q) >= beyond - 1e-9;
  }
};

/// Samples every figure should rest on (issue: p99 is then the 60th worst, not the 5th).
inline constexpr std::uint64_t kSamplesWanted = 6000;

class UsHistogram {
 public:
  /// Buckets 0..limit_us (inclusive). Throws std::invalid_argument when limit_us <= 0.
  explicit UsHistogram(std::int64_t limit_us);

  /// Records a duration in ns (negative counts as 0). RT-safe: no allocation, no lock.
  void add_ns(std::int64_t value_ns) noexcept;
  /// Adds `count` samples of `value_us` (cyclictest's bucket lines). RT-safe.
  void add_us(std::int64_t value_us, std::uint64_t count = 1) noexcept;
  /// Samples known to be above the limit whose values are unknown (cyclictest's overflow line).
  void add_overflows(std::uint64_t count) noexcept { overflows_ += count; total_ += count; }
  /// Raises max to `max_us` (cyclictest's exact max line). RT-safe.
  void note_max_us(double max_us) noexcept;
  /// Adds every sample of `other` (same limit required; throws std::invalid_argument otherwise).
  void merge(const UsHistogram& other);

  /// Smallest bucket value v with at least ceil(q * count) samples <= v; an overflowed
  /// quantile reports the max. Not RT-safe only in that it is meant for after the run.
  [[nodiscard]] double quantile_us(double q) const noexcept;
  [[nodiscard]] Percentiles summary() const noexcept;
  [[nodiscard]] std::uint64_t count() const noexcept { return total_; }
  [[nodiscard]] std::int64_t limit_us() const noexcept { return static_cast<std::int64_t>(counts_.size()) - 1; }
  void clear() noexcept;

 private:
  std::vector<std::uint64_t> counts_;
  std::uint64_t total_ = 0;
  std::uint64_t overflows_ = 0;
  double sum_us_ = 0.0;  // of the in-range samples
  double max_us_ = 0.0;
};

}  // namespace lfc::bench
