#include "lfc/can/memory_bus.hpp"

#include <poll.h>
#include <sys/eventfd.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>

#include "lfc/common/clock.hpp"

namespace lfc::can {

MemoryBus::Endpoint::Endpoint() {
  rx_event_fd_ = ::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
  if (rx_event_fd_ < 0) {
    throw CanError(std::string("in-memory CAN bus: cannot create an eventfd: ") + std::strerror(errno));
  }
}

MemoryBus::Endpoint::~Endpoint() {
  if (rx_event_fd_ >= 0) ::close(rx_event_fd_);
}

IoStatus MemoryBus::Endpoint::send(const Frame& frame) noexcept {
  Frame f = frame;
  f.len = f.len > 8 ? 8 : f.len;
  f.stamp_ns = lfc::realtime_now_ns();
  sent_.fetch_add(1, std::memory_order_relaxed);
  if (!peer_->rx_.try_push(f)) return IoStatus::ok;  // lost at the receiver, counted there
  const std::uint64_t one = 1;
  // EAGAIN only when the counter is at its maximum: the receiver is awake anyway.
  while (::write(peer_->rx_event_fd_, &one, sizeof one) < 0 && errno == EINTR) {
  }
  return IoStatus::ok;
}

IoStatus MemoryBus::Endpoint::receive(Frame& frame, int timeout_ms) noexcept {
  const std::int64_t deadline_ns = timeout_ms > 0 ? lfc::mono_now_ns() + std::int64_t{timeout_ms} * 1'000'000 : 0;
  for (;;) {
    if (rx_.try_pop(frame)) {
      received_.fetch_add(1, std::memory_order_relaxed);
      return IoStatus::ok;
    }
    int wait_ms = timeout_ms;
    if (timeout_ms > 0) {
      const std::int64_t left_ns = deadline_ns - lfc::mono_now_ns();
      if (left_ns <= 0) return IoStatus::timeout;
      wait_ms = static_cast<int>((left_ns + 999'999) / 1'000'000);
    }
    if (timeout_ms == 0) return IoStatus::timeout;
    pollfd p{rx_event_fd_, POLLIN, 0};
    const int r = ::poll(&p, 1, wait_ms);
    if (r < 0 && errno != EINTR) return IoStatus::error;
    if (r > 0) {
      // Consume the wake-ups; the frames themselves are in rx_ (a counter left over from frames
      // already taken only costs one more look at the empty queue).
      std::uint64_t n = 0;
      while (::read(rx_event_fd_, &n, sizeof n) < 0 && errno == EINTR) {
      }
    }
  }
}

MemoryBus::MemoryBus() {
  a_.peer_ = &b_;
  b_.peer_ = &a_;
}

}  // namespace lfc::can
