#pragma once
// Iteration counts for the stress tests: millions in normal builds, a tenth under
// ThreadSanitizer (which slows atomics by 5-15x) so the tsan preset stays under about a minute.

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

}  // namespace lfc::rt::test
