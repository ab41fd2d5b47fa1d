#include "lfc/can/dronecan/messages.hpp"

#include <algorithm>
#include <cmath>

#include "lfc/can/dronecan/bits.hpp"

namespace lfc::dronecan {
namespace {

template <typename T>
T sat(std::int64_t v, std::int64_t lo, std::int64_t hi) noexcept {
  return static_cast<T>(std::clamp(v, lo, hi));
}

std::size_t finish(const BitWriter& w) noexcept { return w.overflow() ? 0 : w.bytes(); }

/// A decode is good when nothing was read past the end and no whole byte is left over.
bool good(const BitReader& r) noexcept { return !r.underflow() && r.bits_left() < 8; }

template <std::size_t N>
void write_dynamic(BitWriter& w, const Float16Array<N>& a, unsigned len_bits) noexcept {
  const std::size_t n = std::min<std::size_t>(a.count, N);
  if (len_bits > 0) w.write_unsigned(n, len_bits);
  for (std::size_t i = 0; i < n; ++i) w.write_float16(a.v[i]);
}

template <std::size_t N>
bool read_dynamic(BitReader& r, Float16Array<N>& a) noexcept {
  const auto n = static_cast<std::size_t>(r.read_unsigned(4));
  if (n > N) return false;
  a.count = static_cast<std::uint8_t>(n);
  for (std::size_t i = 0; i < n; ++i) a.v[i] = r.read_float16();
  return true;
}

}  // namespace

std::size_t encode(const NodeStatus& m, std::span<std::uint8_t> out) noexcept {
  BitWriter w(out);
  w.write_unsigned(m.uptime_sec, 32);
  w.write_unsigned(std::min<unsigned>(m.health, 3), 2);
  w.write_unsigned(std::min<unsigned>(m.mode, 7), 3);
  w.write_unsigned(std::min<unsigned>(m.sub_mode, 7), 3);
  w.write_unsigned(m.vendor_specific_status_code, 16);
  return finish(w);
}

bool decode(std::span<const std::uint8_t> payload, NodeStatus& m) noexcept {
  BitReader r(payload);
  m.uptime_sec = static_cast<std::uint32_t>(r.read_unsigned(32));
  m.health = static_cast<std::uint8_t>(r.read_unsigned(2));
  m.mode = static_cast<std::uint8_t>(r.read_unsigned(3));
  m.sub_mode = static_cast<std::uint8_t>(r.read_unsigned(3));
  m.vendor_specific_status_code = static_cast<std::uint16_t>(r.read_unsigned(16));
  return good(r);
}

std::size_t encode(const RawCommand& m, std::span<std::uint8_t> out) noexcept {
  BitWriter w(out);
  const std::size_t n = std::min<std::size_t>(m.cmd_count, RawCommand::kCapacity);
  for (std::size_t i = 0; i < n; ++i) w.write_signed(sat<std::int16_t>(m.cmd[i], RawCommand::kMin, RawCommand::kMax), 14);
  return finish(w);  // tail-array optimization: no length prefix
}

bool decode(std::span<const std::uint8_t> payload, RawCommand& m) noexcept {
  const std::size_t n = payload.size() * 8 / 14;
  if (n > RawCommand::kCapacity) return false;
  BitReader r(payload);
  m.cmd_count = static_cast<std::uint8_t>(n);
  for (std::size_t i = 0; i < n; ++i) m.cmd[i] = static_cast<std::int16_t>(r.read_signed(14));
  for (std::size_t i = n; i < RawCommand::kCapacity; ++i) m.cmd[i] = 0;
  return good(r);
}

std::size_t encode(const EscStatus& m, std::span<std::uint8_t> out) noexcept {
  BitWriter w(out);
  w.write_unsigned(m.error_count, 32);
  w.write_float16(m.voltage);
  w.write_float16(m.current);
  w.write_float16(m.temperature);
  w.write_signed(sat<std::int32_t>(m.rpm, -131072, 131071), 18);
  w.write_unsigned(std::min<unsigned>(m.power_rating_pct, 127), 7);
  w.write_unsigned(std::min<unsigned>(m.esc_index, 31), 5);
  return finish(w);
}

bool decode(std::span<const std::uint8_t> payload, EscStatus& m) noexcept {
  BitReader r(payload);
  m.error_count = static_cast<std::uint32_t>(r.read_unsigned(32));
  m.voltage = r.read_float16();
  m.current = r.read_float16();
  m.temperature = r.read_float16();
  m.rpm = static_cast<std::int32_t>(r.read_signed(18));
  m.power_rating_pct = static_cast<std::uint8_t>(r.read_unsigned(7));
  m.esc_index = static_cast<std::uint8_t>(r.read_unsigned(5));
  return good(r);
}

std::size_t encode(const AhrsSolution& m, std::span<std::uint8_t> out) noexcept {
  BitWriter w(out);
  w.write_unsigned(m.timestamp_usec, 56);
  for (float q : m.orientation_xyzw) w.write_float16(q);
  w.skip(4);
  write_dynamic(w, m.orientation_covariance, 4);
  for (float x : m.angular_velocity) w.write_float16(x);
  w.skip(4);
  write_dynamic(w, m.angular_velocity_covariance, 4);
  for (float x : m.linear_acceleration) w.write_float16(x);
  write_dynamic(w, m.linear_acceleration_covariance, 0);  // tail-array optimized
  return finish(w);
}

bool decode(std::span<const std::uint8_t> payload, AhrsSolution& m) noexcept {
  BitReader r(payload);
  m.timestamp_usec = r.read_unsigned(56);
  for (float& q : m.orientation_xyzw) q = r.read_float16();
  r.skip(4);
  if (!read_dynamic(r, m.orientation_covariance)) return false;
  for (float& x : m.angular_velocity) x = r.read_float16();
  r.skip(4);
  if (!read_dynamic(r, m.angular_velocity_covariance)) return false;
  for (float& x : m.linear_acceleration) x = r.read_float16();
  if (r.underflow()) return false;
  const std::size_t n = r.bits_left() / 16;
  if (n > 9) return false;
  m.linear_acceleration_covariance.count = static_cast<std::uint8_t>(n);
  for (std::size_t i = 0; i < n; ++i) m.linear_acceleration_covariance.v[i] = r.read_float16();
  return good(r);
}

std::size_t encode(const AttitudeSetpoint& m, std::span<std::uint8_t> out) noexcept {
  BitWriter w(out);
  w.write_bool(m.armed);
  w.write_unsigned(std::min<unsigned>(m.yaw_mode, 3), 2);
  w.skip(5);
  w.write_float16(m.roll);
  w.write_float16(m.pitch);
  w.write_float16(m.yaw);
  w.write_float16(m.thrust);
  return finish(w);
}

bool decode(std::span<const std::uint8_t> payload, AttitudeSetpoint& m) noexcept {
  BitReader r(payload);
  m.armed = r.read_bool();
  m.yaw_mode = static_cast<std::uint8_t>(r.read_unsigned(2));
  r.skip(5);
  m.roll = r.read_float16();
  m.pitch = r.read_float16();
  m.yaw = r.read_float16();
  m.thrust = r.read_float16();
  return good(r);
}

}  // namespace lfc::dronecan
