#include "lfc/can/dronecan/candump.hpp"

#include <cstdint>

namespace lfc::dronecan {
namespace {

int hex_value(char c) noexcept {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

bool is_space(char c) noexcept { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f'; }

std::string_view trim(std::string_view s) noexcept {
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

/// Parses "(SEC.USEC)"; returns false when malformed.
bool parse_stamp(std::string_view s, std::int64_t& ns) noexcept {
  if (s.size() < 3 || s.front() != '(' || s.back() != ')') return false;
  s = s.substr(1, s.size() - 2);
  std::int64_t sec = 0;
  std::int64_t frac = 0;
  int frac_digits = 0;
  bool dot = false;
  int sec_digits = 0;
  for (char c : s) {
    if (c == '.') {
      if (dot) return false;
      dot = true;
      continue;
    }
    const int v = hex_value(c);
    if (v < 0 || v > 9) return false;
    if (!dot) {
      if (++sec_digits > 12) return false;
      sec = sec * 10 + v;
    } else {
      if (++frac_digits > 9) return false;
      frac = frac * 10 + v;
    }
  }
  if (sec_digits == 0) return false;
  for (int i = frac_digits; i < 9; ++i) frac *= 10;
  ns = sec * 1'000'000'000LL + frac;
  return true;
}

}  // namespace

const char* parse_frame_line(std::string_view line, can::Frame& frame) noexcept {
  line = trim(line);
  if (line.empty()) return "empty line";
  can::Frame f;
  if (line.front() == '(') {
    const std::size_t close = line.find(')');
    if (close == std::string_view::npos || !parse_stamp(line.substr(0, close + 1), f.stamp_ns)) {
      return "bad timestamp (expected '(SECONDS.MICROSECONDS)')";
    }
    line = trim(line.substr(close + 1));
    const std::size_t sp = line.find_first_of(" \t");
    if (sp == std::string_view::npos) return "expected 'IFACE ID#DATA' after the timestamp";
    line = trim(line.substr(sp));
  }
  const std::size_t hash = line.find('#');
  if (hash == std::string_view::npos) return "missing '#' between ID and DATA";
  const std::string_view id = line.substr(0, hash);
  std::string_view data = line.substr(hash + 1);
  if (id.size() != 3 && id.size() != 8) return "the ID must have 3 (standard) or 8 (extended) hex digits";
  std::uint32_t v = 0;
  for (char c : id) {
    const int h = hex_value(c);
    if (h < 0) return "the ID is not hexadecimal";
    v = (v << 4) | static_cast<std::uint32_t>(h);
  }
  if (id.size() == 8 && v > 0x1FFFFFFFU) return "extended ID above 0x1FFFFFFF (error/RTR flags are not accepted)";
  if (id.size() == 3 && v > 0x7FFU) return "standard ID above 0x7FF";
  f.id = v;
  f.extended = id.size() == 8;
  if (!data.empty() && data.front() == '#') return "CAN FD frames ('##') are not supported";
  if (!data.empty() && (data.front() == 'R' || data.front() == 'r')) return "remote (RTR) frames are not supported";
  std::size_t n = 0;
  std::size_t i = 0;
  while (i < data.size()) {
    if (data[i] == '.') {
      ++i;
      continue;
    }
    if (i + 1 >= data.size()) return "DATA has an odd number of hex digits";
    const int hi = hex_value(data[i]);
    const int lo = hex_value(data[i + 1]);
    if (hi < 0 || lo < 0) return "DATA is not hexadecimal";
    if (n == 8) return "DATA is longer than 8 bytes";
    f.data[n++] = static_cast<std::uint8_t>((hi << 4) | lo);
    i += 2;
  }
  f.len = static_cast<std::uint8_t>(n);
  frame = f;
  return nullptr;
}

std::size_t format_frame(const can::Frame& frame, std::span<char> out) noexcept {
  static constexpr char kHex[] = "0123456789ABCDEF";
  const std::size_t id_digits = frame.extended ? 8 : 3;
  const std::size_t len = frame.len > 8 ? 8 : frame.len;
  const std::size_t total = id_digits + 1 + 2 * len;
  if (out.size() < total + 1) return 0;
  std::size_t k = 0;
  for (std::size_t i = id_digits; i-- > 0;) out[k++] = kHex[(frame.id >> (4 * i)) & 0xFU];
  out[k++] = '#';
  for (std::size_t i = 0; i < len; ++i) {
    out[k++] = kHex[frame.data[i] >> 4];
    out[k++] = kHex[frame.data[i] & 0xFU];
  }
  out[k] = '\0';
  return k;
}

}  // namespace lfc::dronecan
