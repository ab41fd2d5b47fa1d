#pragma once
// DSDL bit packing and float16. Pure, RT-safe (fixed caller-provided buffers, no allocation).
//
// DSDL v0 packs fields without alignment: a value of N bits is cut into its little-endian
// bytes; each whole byte is written as 8 bits and the remaining top N%8 bits as an N%8-bit
// group, every group most significant bit first into the stream (a 14-bit value is its low
// byte followed by its top 6 bits).

#include <cstddef>
#include <cstdint>
#include <span>

namespace lfc::dronecan {

/// Writes bit fields into a caller's buffer. Writing past the end sets overflow() and is
/// otherwise ignored; the buffer must be zeroed by the caller or by the constructor (it is).
class BitWriter {
 public:
  explicit BitWriter(std::span<std::uint8_t> buf) noexcept;
  void write_unsigned(std::uint64_t value, unsigned bits) noexcept;
  void write_signed(std::int64_t value, unsigned bits) noexcept;
  void write_bool(bool v) noexcept { write_unsigned(v ? 1U : 0U, 1); }
  void write_float16(float v) noexcept;
  void write_float32(float v) noexcept;
  void skip(unsigned bits) noexcept { write_unsigned(0, bits); }
  [[nodiscard]] std::size_t bit_offset() const noexcept { return bit_; }
  /// Bytes used so far (bits rounded up).
  [[nodiscard]] std::size_t bytes() const noexcept { return (bit_ + 7) / 8; }
  [[nodiscard]] bool overflow() const noexcept { return overflow_; }

 private:
  void put_group(std::uint8_t group, unsigned n) noexcept;
  std::span<std::uint8_t> buf_;
  std::size_t bit_ = 0;
  bool overflow_ = false;
};

/// Reads bit fields. Reading past the end returns zeros and sets underflow().
class BitReader {
 public:
  explicit BitReader(std::span<const std::uint8_t> buf) noexcept : buf_(buf) {}
  std::uint64_t read_unsigned(unsigned bits) noexcept;
  std::int64_t read_signed(unsigned bits) noexcept;
  bool read_bool() noexcept { return read_unsigned(1) != 0; }
  float read_float16() noexcept;
  float read_float32() noexcept;
  void skip(unsigned bits) noexcept { (void)read_unsigned(bits); }
  [[nodiscard]] std::size_t bit_offset() const noexcept { return bit_; }
  [[nodiscard]] std::size_t bits_left() const noexcept {
    return bit_ >= buf_.size() * 8 ? 0 : buf_.size() * 8 - bit_;
  }
  [[nodiscard]] bool underflow() const noexcept { return underflow_; }

 private:
  std::uint8_t get_group(unsigned n) noexcept;
  std::span<const std::uint8_t> buf_;
  std::size_t bit_ = 0;
  bool underflow_ = false;
};

/// IEEE 754 binary32 -> binary16, round to nearest even; finite values beyond +-65504
/// saturate to +-65504 (DSDL "saturated float16"), infinities stay infinite, NaN -> 0x7FFF.
std::uint16_t float_to_half(float v) noexcept;
/// IEEE 754 binary16 -> binary32 (exact).
float half_to_float(std::uint16_t h) noexcept;

}  // namespace lfc::dronecan
