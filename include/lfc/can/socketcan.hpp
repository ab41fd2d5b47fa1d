#pragma once
// lfc::can::Socket: an RAII raw SocketCAN socket bound to one interface by name.
//
// Threading: one thread sends and one receives at a time; the socket is non-blocking, so send()
// never blocks an RT thread (a full transmit queue is reported, not waited on).
// Errors: the constructor throws CanError naming the interface and the reason (missing
// interface, no CAN support in the kernel); send() and receive() return a status, never throw.

#include <linux/can.h>

#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>

namespace lfc::can {

class CanError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One classic CAN frame as lfc handles it: 29-bit extended ID (DroneCAN uses no others).
struct Frame {
  std::uint32_t id = 0;        ///< 29-bit identifier, without flag bits
  bool extended = true;        ///< false for an 11-bit frame (received from other traffic only)
  std::uint8_t len = 0;        ///< 0..8
  std::uint8_t data[8] = {};
  std::int64_t stamp_ns = 0;   ///< receive time (CLOCK_REALTIME from the kernel), 0 when sent
};

enum class IoStatus {
  ok,
  would_block,   ///< nothing to receive / transmit queue full (ENOBUFS, EAGAIN): frame not sent
  timeout,
  error,         ///< interface down or gone, or another socket error; see last_errno()
};

class Socket {
 public:
  /// Opens a raw CAN socket on `interface` (e.g. "vcan0"). Throws CanError.
  explicit Socket(const std::string& interface);
  ~Socket();
  Socket(const Socket&) = delete;
  Socket& operator=(const Socket&) = delete;
  Socket(Socket&&) = delete;
  Socket& operator=(Socket&&) = delete;

  /// Non-blocking send. RT-safe.
  IoStatus send(const Frame& frame) noexcept;
  /// Waits up to timeout_ms (0: poll, -1: forever) for one frame. RT-safe.
  IoStatus receive(Frame& frame, int timeout_ms) noexcept;

  [[nodiscard]] int fd() const noexcept { return fd_; }
  [[nodiscard]] int last_errno() const noexcept { return last_errno_; }
  [[nodiscard]] const std::string& interface() const noexcept { return interface_; }

 private:
  std::string interface_;
  int fd_ = -1;
  int last_errno_ = 0;
};

}  // namespace lfc::can
