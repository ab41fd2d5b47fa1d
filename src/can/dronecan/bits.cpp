#include "lfc/can/dronecan/bits.hpp"

#include <bit>
#include <cmath>
#include <cstring>

namespace lfc::dronecan {

BitWriter::BitWriter(std::span<std::uint8_t> buf) noexcept : buf_(buf) {
  for (auto& b : buf_) b = 0;
}

void BitWriter::put_group(std::uint8_t group, unsigned n) noexcept {
  for (unsigned k = n; k-- > 0;) {
    if (bit_ / 8 >= buf_.size()) {
      overflow_ = true;
      return;
    }
    if (((group >> k) & 1U) != 0) buf_[bit_ / 8] = static_cast<std::uint8_t>(buf_[bit_ / 8] | (0x80U >> (bit_ % 8)));
    ++bit_;
  }
}

void BitWriter::write_unsigned(std::uint64_t value, unsigned bits) noexcept {
  if (bits == 0 || bits > 64) return;
  if (bits < 64) value &= (1ULL << bits) - 1;
  unsigned left = bits;
  while (left > 0) {
    const unsigned n = left >= 8 ? 8 : left;
    put_group(static_cast<std::uint8_t>(value & 0xFFU), n);
    value >>= 8;
    left -= n;
  }
}

void BitWriter::write_signed(std::int64_t value, unsigned bits) noexcept {
  write_unsigned(static_cast<std::uint64_t>(value), bits);
}

void BitWriter::write_float16(float v) noexcept { write_unsigned(float_to_half(v), 16); }

void BitWriter::write_float32(float v) noexcept { write_unsigned(std::bit_cast<std::uint32_t>(v), 32); }

std::uint8_t BitReader::get_group(unsigned n) noexcept {
  std::uint8_t g = 0;
  for (unsigned k = 0; k < n; ++k) {
    unsigned bit = 0;
    if (bit_ / 8 < buf_.size()) {
      bit = (buf_[bit_ / 8] >> (7 - bit_ % 8)) & 1U;
      ++bit_;
    } else {
      underflow_ = true;
    }
    g = static_cast<std::uint8_t>((static_cast<unsigned>(g) << 1U) | bit);
  }
  return g;
}

std::uint64_t BitReader::read_unsigned(unsigned bits) noexcept {
  if (bits == 0 || bits > 64) return 0;
  std::uint64_t v = 0;
  unsigned shift = 0;
  unsigned left = bits;
  while (left > 0) {
    const unsigned n = left >= 8 ? 8 : left;
    v |= static_cast<std::uint64_t>(get_group(n)) << shift;
    shift += 8;
    left -= n;
  }
  return v;
}

std::int64_t BitReader::read_signed(unsigned bits) noexcept {
  const std::uint64_t u = read_unsigned(bits);
  if (bits == 0 || bits >= 64) return static_cast<std::int64_t>(u);
  const std::uint64_t sign = 1ULL << (bits - 1);
  return static_cast<std::int64_t>((u ^ sign) - sign);
}

float BitReader::read_float16() noexcept { return half_to_float(static_cast<std::uint16_t>(read_unsigned(16))); }

float BitReader::read_float32() noexcept { return std::bit_cast<float>(static_cast<std::uint32_t>(read_unsigned(32))); }

std::uint16_t float_to_half(float v) noexcept {
  const std::uint32_t f = std::bit_cast<std::uint32_t>(v);
  const std::uint16_t sign = static_cast<std::uint16_t>((f >> 16) & 0x8000U);
  if (std::isnan(v)) return 0x7FFF;
  if (std::isinf(v)) return static_cast<std::uint16_t>(sign | 0x7C00U);
  const float a = std::fabs(v);
  if (a >= 65520.0F) return static_cast<std::uint16_t>(sign | 0x7BFFU);  // would round to inf: saturate
  const int exp = static_cast<int>((f >> 23) & 0xFFU) - 127;
  std::uint32_t mant = f & 0x7FFFFFU;
  if (exp < -24) {
    // Below half the smallest subnormal: rounds to zero, except exactly-representable edge handled below.
    if (exp == -25 && mant != 0) return static_cast<std::uint16_t>(sign | 1U);
    return sign;
  }
  if (exp < -14) {
    // Subnormal half: value = m * 2^-24.
    mant |= 0x800000U;
    const int shift = -exp - 14 + 13;  // 14..23 + ...
    const std::uint32_t m = mant >> shift;
    const std::uint32_t rem = mant & ((1U << shift) - 1U);
    const std::uint32_t half = 1U << (shift - 1);
    std::uint32_t r = m;
    if (rem > half || (rem == half && (m & 1U) != 0)) ++r;
    return static_cast<std::uint16_t>(sign | r);
  }
  std::uint32_t h = (static_cast<std::uint32_t>(exp + 15) << 10) | (mant >> 13);
  const std::uint32_t rem = mant & 0x1FFFU;
  if (rem > 0x1000U || (rem == 0x1000U && (h & 1U) != 0)) ++h;  // a carry into the exponent is correct
  return static_cast<std::uint16_t>(sign | h);
}

float half_to_float(std::uint16_t h) noexcept {
  const std::uint32_t sign = static_cast<std::uint32_t>(h & 0x8000U) << 16;
  const std::uint32_t exp = (h >> 10) & 0x1FU;
  const std::uint32_t mant = h & 0x3FFU;
  if (exp == 0) {
    const float m = std::ldexp(static_cast<float>(mant), -24);
    return sign != 0 ? -m : m;
  }
  if (exp == 31) return std::bit_cast<float>(sign | 0x7F800000U | (mant << 13));
  return std::bit_cast<float>(sign | ((exp + 112) << 23) | (mant << 13));
}

}  // namespace lfc::dronecan
