#pragma once
// Iteration counts for the stress tests: millions in normal builds, a tenth under
// ThreadSanitizer (which slows atomics by 5-15x) so the tsan preset stays under about a minute.

#include <array>
#include <cstddef>
#include <cstdint>

namespace lfc::rt::test {

#if defined(__SANITIZE_THREAD__) || defined(__SANITIZE_ADDRESS__)
inline constexpr bool kSanitized = true;
#else
inline constexpr bool kSanitized = false;
#endif

inline constexpr std::uint64_t scaled(std::uint64_t n) { return kSanitized ? n / 10 : n; }

/// A payload word derived from a sequence number, so a reader can check a value is whole.
inline constexpr std::uint64_t mix(std::uint64_t seq, std::uint64_t lane) {
  std::uint64_t x = seq * 0x9E3779B97F4A7C15ULL + lane * 0xBF58476D1CE4E5B9ULL;
  x ^= x >> 31;
  x *= 0x94D049BB133111EBULL;
  return x ^ (x >> 29);
}

/// A checksummed payload: Words words derived from `seq`, so a reader can tell a whole value from
/// a torn or corrupted one.
template <std::size_t Words>
struct Checked {
  std::uint64_t seq = 0;
  std::array<std::uint64_t, Words> words{};
  std::uint64_t checksum = 0;

  static Checked make(std::uint64_t seq_in) {
    Checked c;
    c.seq = seq_in;
    c.checksum = seq_in;
    for (std::size_t i = 0; i < Words; ++i) {
      c.words[i] = mix(seq_in, i);
      c.checksum += c.words[i];
    }
    return c;
  }
  [[nodiscard]] bool whole() const {
    std::uint64_t sum = seq;
    for (std::size_t i = 0; i < Words; ++i) {
      if (words[i] != mix(seq, i)) return false;
      sum += words[i];
    }
    return sum == checksum;
  }
};

}  // namespace lfc::rt::test
