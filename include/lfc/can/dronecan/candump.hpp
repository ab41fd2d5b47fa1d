#pragma once
// can-utils text notation for frames: "ID#DATA" (cansend, candump -L without the prefix) and
// "(SEC.USEC) IFACE ID#DATA" (candump -L). A 3-digit ID is an 11-bit frame, an 8-digit ID a
// 29-bit one; DATA is 0..8 bytes as hex pairs, optionally separated by '.'. Remote (R) and CAN
// FD (##) frames are refused. Pure, RT-safe (no allocation).

#include <cstddef>
#include <span>
#include <string_view>

#include "lfc/can/frame.hpp"

namespace lfc::dronecan {

/// Parses one line (surrounding white space and a trailing '\r' allowed). On success fills
/// `frame` (stamp_ns from the "(SEC.USEC)" prefix, else 0) and returns nullptr; on failure
/// returns a static message saying what is wrong.
const char* parse_frame_line(std::string_view line, can::Frame& frame) noexcept;

/// Writes "ID#DATA" (8 upper-case hex digits for an extended ID, 3 for a standard one) and a
/// terminating NUL into `out`; returns the length without the NUL, 0 if `out` is too small
/// (26 bytes always suffice).
std::size_t format_frame(const can::Frame& frame, std::span<char> out) noexcept;

}  // namespace lfc::dronecan
