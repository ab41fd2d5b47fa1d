#include "us_histogram.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace lfc::bench {

UsHistogram::UsHistogram(std::int64_t limit_us) {
  if (limit_us <= 0) throw std::invalid_argument("UsHistogram: limit_us " + std::to_string(limit_us) + " must be > 0");
  counts_.assign(static_cast<std::size_t>(limit_us) + 1, 0);
}

void UsHistogram::add_ns(std::int64_t value_ns) noexcept {
  const std::int64_t ns = std::max<std::int64_t>(value_ns, 0);
  const std::int64_t us = ns / 1000;
  max_us_ = std::max(max_us_, static_cast<double>(ns) / 1e3);
  if (us > limit_us()) {
    ++overflows_;
    ++total_;
    return;
  }
  ++counts_[static_cast<std::size_t>(us)];
  ++total_;
  sum_us_ += static_cast<double>(ns) / 1e3;
}

void UsHistogram::add_us(std::int64_t value_us, std::uint64_t count) noexcept {
  const std::int64_t us = std::max<std::int64_t>(value_us, 0);
  if (count == 0) return;
  max_us_ = std::max(max_us_, static_cast<double>(us));
  if (us > limit_us()) {
    overflows_ += count;
    total_ += count;
    return;
  }
  counts_[static_cast<std::size_t>(us)] += count;
  total_ += count;
  sum_us_ += static_cast<double>(us) * static_cast<double>(count);
}

void UsHistogram::note_max_us(double max_us) noexcept { max_us_ = std::max(max_us_, max_us); }

void UsHistogram::merge(const UsHistogram& other) {
  if (other.counts_.size() != counts_.size()) {
    throw std::invalid_argument("UsHistogram::merge: limits differ (" + std::to_string(limit_us()) + " vs " +
                                std::to_string(other.limit_us()) + " us)");
  }
  for (std::size_t i = 0; i < counts_.size(); ++i) counts_[i] += other.counts_[i];
  total_ += other.total_;
  overflows_ += other.overflows_;
  sum_us_ += other.sum_us_;
  max_us_ = std::max(max_us_, other.max_us_);
}

double UsHistogram::quantile_us(double q) const noexcept {
  if (total_ == 0) return 0.0;
  const double clamped = std::clamp(q, 0.0, 1.0);
  const auto need = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::ceil(clamped * static_cast<double>(total_))));
  std::uint64_t cum = 0;
  for (std::size_t i = 0; i < counts_.size(); ++i) {
    cum += counts_[i];
    if (cum >= need) return std::min(static_cast<double>(i), max_us_);
  }
  return max_us_;
}

Percentiles UsHistogram::summary() const noexcept {
  Percentiles p;
  p.count = total_;
  p.overflows = overflows_;
  if (total_ == 0) return p;
  p.p50_us = quantile_us(0.5);
  p.p99_us = quantile_us(0.99);
  p.p999_us = quantile_us(0.999);
  p.max_us = max_us_;
  const std::uint64_t in_range = total_ - overflows_;
  p.mean_us = in_range > 0 ? sum_us_ / static_cast<double>(in_range) : max_us_;
  return p;
}

void UsHistogram::clear() noexcept {
  std::fill(counts_.begin(), counts_.end(), 0);
  total_ = overflows_ = 0;
  sum_us_ = max_us_ = 0.0;
}

}  // namespace lfc::bench
