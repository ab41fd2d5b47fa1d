#include "lfc/rt/histogram.hpp"

#include <bit>
#include <cmath>

namespace lfc::rt {

std::size_t LatencyHistogram::bucket_of(std::uint64_t value) noexcept {
  if (value < kSubBuckets) return static_cast<std::size_t>(value);
  const int exponent = 63 - std::countl_zero(value);  // >= kSubBits
  if (exponent > kMaxExponent) return kBuckets - 1;
  const std::uint64_t sub = (value >> (exponent - kSubBits)) & (kSubBuckets - 1);
  return kSubBuckets + static_cast<std::size_t>(exponent - kSubBits) * kSubBuckets +
         static_cast<std::size_t>(sub);
}

std::uint64_t LatencyHistogram::bucket_upper(std::size_t index) noexcept {
  if (index < kSubBuckets) return index;
  const std::size_t group = (index - kSubBuckets) / kSubBuckets;
  const std::uint64_t sub = (index - kSubBuckets) % kSubBuckets;
  const int shift = static_cast<int>(group);  // exponent - kSubBits
  const std::uint64_t lower = (kSubBuckets + sub) << shift;
  return lower + (std::uint64_t{1} << shift) - 1;
}

std::uint64_t LatencyHistogram::copy_counts(Counts& out) const noexcept {
  std::uint64_t total = 0;
  for (std::size_t i = 0; i < kBuckets; ++i) {
    out[i] = buckets_[i].load(std::memory_order_relaxed);
    total += out[i];
  }
  return total;
}

std::int64_t LatencyHistogram::quantile_of(const Counts& counts, std::uint64_t total, double q) const noexcept {
  if (total == 0) return 0;
  const double clamped = q < 0.0 ? 0.0 : (q > 1.0 ? 1.0 : q);
  // The rank of the sample at quantile q (1-based, nearest-rank definition).
  auto rank = static_cast<std::uint64_t>(std::ceil(clamped * static_cast<double>(total)));
  if (rank == 0) rank = 1;
  std::uint64_t seen = 0;
  const std::uint64_t top = max_.load(std::memory_order_relaxed);
  for (std::size_t i = 0; i < kBuckets; ++i) {
    seen += counts[i];
    if (seen >= rank) {
      const std::uint64_t upper = bucket_upper(i);
      return static_cast<std::int64_t>(upper < top ? upper : top);
    }
  }
  return static_cast<std::int64_t>(top);
}

HistogramSummary LatencyHistogram::summary() const noexcept {
  Counts counts{};
  const std::uint64_t total = copy_counts(counts);
  HistogramSummary s;
  if (total == 0) return s;
  s.count = total;
  s.p50_ns = quantile_of(counts, total, 0.50);
  s.p99_ns = quantile_of(counts, total, 0.99);
  s.p999_ns = quantile_of(counts, total, 0.999);
  s.max_ns = max();
  const std::uint64_t n = count();
  s.mean_ns = n == 0 ? 0 : static_cast<std::int64_t>(sum_.load(std::memory_order_relaxed) / n);
  return s;
}

std::int64_t LatencyHistogram::quantile(double q) const noexcept {
  Counts counts{};
  const std::uint64_t total = copy_counts(counts);
  return quantile_of(counts, total, q);
}

void LatencyHistogram::reset() noexcept {
  for (auto& b : buckets_) b.store(0, std::memory_order_relaxed);
  count_.store(0, std::memory_order_relaxed);
  sum_.store(0, std::memory_order_relaxed);
  max_.store(0, std::memory_order_relaxed);
}

}  // namespace lfc::rt
