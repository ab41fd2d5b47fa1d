#include "lfc/can/socketcan.hpp"

#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace lfc::can {

Socket::Socket(const std::string& interface) : interface_(interface) {
  if (interface.empty() || interface.size() >= IFNAMSIZ) {
    throw CanError("CAN interface name '" + interface + "' is empty or longer than " +
                   std::to_string(IFNAMSIZ - 1) + " characters");
  }
  fd_ = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd_ < 0) {
    const int e = errno;
    throw CanError("cannot open a CAN socket for " + interface + ": " + std::strerror(e) +
                   (e == EAFNOSUPPORT ? " (this kernel has no SocketCAN; run under scripts/vcan-run)" : ""));
  }
  const unsigned index = if_nametoindex(interface.c_str());
  if (index == 0) {
    const int e = errno;
    ::close(fd_);
    throw CanError("CAN interface " + interface + " not found: " + std::strerror(e));
  }
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = static_cast<int>(index);
  if (::bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) != 0) {
    const int e = errno;
    ::close(fd_);
    throw CanError("cannot bind CAN socket to " + interface + ": " + std::strerror(e));
  }
}

Socket::~Socket() {
  if (fd_ >= 0) ::close(fd_);
}

IoStatus Socket::send(const Frame& frame) noexcept {
  can_frame raw{};
  raw.can_id = frame.extended ? ((frame.id & CAN_EFF_MASK) | CAN_EFF_FLAG) : (frame.id & CAN_SFF_MASK);
  raw.len = frame.len > 8 ? 8 : frame.len;
  std::memcpy(raw.data, frame.data, raw.len);
  for (;;) {
    const ssize_t n = ::write(fd_, &raw, sizeof(raw));
    if (n == static_cast<ssize_t>(sizeof(raw))) return IoStatus::ok;
    if (n < 0 && errno == EINTR) continue;
    last_errno_ = n < 0 ? errno : EIO;
    return (last_errno_ == ENOBUFS || last_errno_ == EAGAIN) ? IoStatus::would_block : IoStatus::error;
  }
}

IoStatus Socket::receive(Frame& frame, int timeout_ms) noexcept {
  pollfd p{fd_, POLLIN, 0};
  for (;;) {
    const int r = ::poll(&p, 1, timeout_ms);
    if (r < 0 && errno == EINTR) continue;
    if (r < 0) {
      last_errno_ = errno;
      return IoStatus::error;
    }
    if (r == 0) return IoStatus::timeout;
    break;
  }
  can_frame raw{};
  for (;;) {
    const ssize_t n = ::read(fd_, &raw, sizeof(raw));
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      last_errno_ = errno;
      return errno == EAGAIN ? IoStatus::would_block : IoStatus::error;
    }
    if (n != static_cast<ssize_t>(sizeof(raw))) {
      last_errno_ = EIO;
      return IoStatus::error;
    }
    break;
  }
  frame.extended = (raw.can_id & CAN_EFF_FLAG) != 0;
  frame.id = raw.can_id & (frame.extended ? CAN_EFF_MASK : CAN_SFF_MASK);
  frame.len = raw.len > 8 ? 8 : raw.len;
  std::memcpy(frame.data, raw.data, frame.len);
  return IoStatus::ok;
}

}  // namespace lfc::can
