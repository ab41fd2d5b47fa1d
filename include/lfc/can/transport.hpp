#pragma once
// lfc::can::Transport: what a DroneCAN node needs from a CAN bus: send a frame, receive one
// with a timeout, watch the link. Two implementations:
//   - lfc::can::Socket (socketcan.hpp): a raw SocketCAN socket, the shipped path;
//   - lfc::can::MemoryBus::Endpoint (memory_bus.hpp): an in-process bus between two endpoints,
//     for lfcd's benchmark mode on a kernel without CAN (docs/benchmarks.md).
//
// Contract shared by both: send() never waits (a full transmit path is would_block, the frame
// is not sent); receive() waits at most its timeout; Frame::stamp_ns of a received frame is the
// bus's receive time on CLOCK_REALTIME (0 when unknown); no method throws.
// Threading: one thread owns a Transport (send, receive and check_link from the same thread).
// RT-safety: every method is RT-safe in both implementations (system calls only, no
// allocation, no lock).

#include <cstdint>

#include "lfc/can/frame.hpp"

namespace lfc::can {

enum class IoStatus {
  ok,
  would_block,   ///< nothing to receive / transmit queue full (ENOBUFS, EAGAIN): frame not sent
  timeout,       ///< receive(): nothing arrived within the timeout
  bus_event,     ///< receive(): an error frame arrived and updated bus_state(); no data frame
  link_down,     ///< the interface is down or gone (ENETDOWN, ENODEV, ENXIO); call check_link()
  error,         ///< another socket error; see last_errno()
};

const char* to_string(IoStatus s) noexcept;

/// Interface state as seen by check_link().
enum class LinkState : std::uint8_t { up, down, gone };
const char* to_string(LinkState s) noexcept;

/// What check_link() observed since the previous call.
enum class LinkEvent : std::uint8_t {
  none,        ///< no change
  went_down,   ///< interface exists but is administratively down
  disappeared, ///< interface no longer exists
  came_up,     ///< interface is up again (same index; the socket kept working)
  reopened,    ///< interface re-created: the socket was rebound to it
};
const char* to_string(LinkEvent e) noexcept;

class Transport {
 public:
  Transport() = default;
  Transport(const Transport&) = delete;
  Transport& operator=(const Transport&) = delete;
  Transport(Transport&&) = delete;
  Transport& operator=(Transport&&) = delete;
  virtual ~Transport() = default;

  /// Non-blocking send of one frame. RT-safe.
  virtual IoStatus send(const Frame& frame) noexcept = 0;
  /// Waits up to timeout_ms (0: poll, -1: forever) for one frame. RT-safe.
  virtual IoStatus receive(Frame& frame, int timeout_ms) noexcept = 0;
  /// Looks at the link (and repairs it where the implementation can). RT-safe.
  virtual LinkEvent check_link() noexcept = 0;
  [[nodiscard]] virtual LinkState link_state() const noexcept = 0;
};

}  // namespace lfc::can
