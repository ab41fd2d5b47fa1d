#pragma once
// DroneCAN checksums, all constexpr and RT-safe (no allocation, no state beyond the value):
//  - CRC-16-CCITT-FALSE (init 0xFFFF, poly 0x1021, not reflected, xorout 0): the multi-frame
//    transfer CRC, seeded with the 64-bit data type signature (little-endian) then the payload.
//  - CRC-64-WE (init and xorout all ones, poly 0x42F0E1EBA9EA3693, not reflected): the DSDL
//    signature hash; `Crc64We(extend_from)` continues a previous signature, as DSDL v0 does
//    when it folds nested types' signatures into a data type signature.

#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

namespace lfc::dronecan {

class Crc16 {
 public:
  constexpr Crc16() noexcept = default;
  constexpr void add(std::uint8_t byte) noexcept {
    value_ = static_cast<std::uint16_t>(value_ ^ (static_cast<unsigned>(byte) << 8U));
    for (int i = 0; i < 8; ++i) {
      const unsigned shifted = static_cast<unsigned>(value_) << 1U;
      value_ = static_cast<std::uint16_t>((value_ & 0x8000U) != 0 ? shifted ^ 0x1021U : shifted);
    }
  }
  constexpr void add(std::span<const std::uint8_t> bytes) noexcept {
    for (std::uint8_t b : bytes) add(b);
  }
  /// Feeds a 64-bit data type signature, least significant byte first.
  constexpr void add_signature(std::uint64_t signature) noexcept {
    for (int i = 0; i < 8; ++i) add(static_cast<std::uint8_t>(signature >> (8 * i)));
  }
  [[nodiscard]] constexpr std::uint16_t value() const noexcept { return value_; }

 private:
  std::uint16_t value_ = 0xFFFF;
};

/// CRC-16-CCITT-FALSE of a byte string (check value of "123456789" is 0x29B1).
constexpr std::uint16_t crc16_ccitt_false(std::string_view text) noexcept {
  Crc16 c;
  for (char ch : text) c.add(static_cast<std::uint8_t>(ch));
  return c.value();
}

class Crc64We {
 public:
  constexpr Crc64We() noexcept = default;
  /// Continues from a finished CRC-64-WE value (DSDL signature extension).
  constexpr explicit Crc64We(std::uint64_t extend_from) noexcept : crc_(extend_from ^ kMask) {}
  constexpr void add(std::uint8_t byte) noexcept {
    crc_ ^= static_cast<std::uint64_t>(byte) << 56;
    for (int i = 0; i < 8; ++i) {
      crc_ = (crc_ & (1ULL << 63)) != 0 ? (crc_ << 1) ^ kPoly : crc_ << 1;
    }
  }
  constexpr void add(std::string_view text) noexcept {
    for (char ch : text) add(static_cast<std::uint8_t>(ch));
  }
  /// Feeds a 64-bit value least significant byte first.
  constexpr void add_u64_le(std::uint64_t v) noexcept {
    for (int i = 0; i < 8; ++i) add(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  [[nodiscard]] constexpr std::uint64_t value() const noexcept { return crc_ ^ kMask; }

 private:
  static constexpr std::uint64_t kPoly = 0x42F0E1EBA9EA3693ULL;
  static constexpr std::uint64_t kMask = ~0ULL;
  std::uint64_t crc_ = kMask;
};

/// CRC-64-WE of a byte string (check value of "123456789" is 0x62EC59E3F1A4F00A).
constexpr std::uint64_t crc64_we(std::string_view text) noexcept {
  Crc64We c;
  c.add(text);
  return c.value();
}

}  // namespace lfc::dronecan
