#pragma once
// lfc::can::Frame: one classic CAN frame as lfc handles it, independent of any I/O (the
// DroneCAN codec uses it without including SocketCAN headers). Plain value type, RT-safe.

#include <cstdint>

namespace lfc::can {

/// One classic CAN frame. DroneCAN uses 29-bit extended IDs only; 11-bit frames can still be
/// received from other traffic on a shared bus and are marked `extended = false`.
struct Frame {
  std::uint32_t id = 0;        ///< 11- or 29-bit identifier, without flag bits
  bool extended = true;        ///< false for an 11-bit frame (received from other traffic only)
  std::uint8_t len = 0;        ///< 0..8
  std::uint8_t data[8] = {};
  std::int64_t stamp_ns = 0;   ///< kernel receive time (CLOCK_REALTIME, ns); 0 when unknown / sent
};

}  // namespace lfc::can
