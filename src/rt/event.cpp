#include "lfc/rt/event.hpp"

#include <poll.h>
#include <sys/eventfd.h>
#include <unistd.h>

#include <cerrno>
#include <system_error>

#include "lfc/common/clock.hpp"

namespace lfc::rt {

Event::Event() : fd_(::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC)) {
  if (fd_ < 0) throw std::system_error(errno, std::generic_category(), "lfc::rt::Event: eventfd()");
}

Event::~Event() {
  if (fd_ >= 0) ::close(fd_);
}

void Event::signal() noexcept {
  last_signal_ns_.store(mono_now_ns(), std::memory_order_release);
  signals_.fetch_add(1, std::memory_order_relaxed);
  const std::uint64_t one = 1;
  // EAGAIN means the counter is saturated: the waiter will wake anyway.
  while (::write(fd_, &one, sizeof one) < 0 && errno == EINTR) {
  }
}

WaitResult Event::wait_for(std::int64_t timeout_ns, std::int64_t started_ns) noexcept {
  const std::int64_t timeout = timeout_ns < 0 ? 0 : timeout_ns;
  // The clock is read only when the wait is interrupted and the caller gave no start time: on a
  // machine without a vDSO clock (the test guest) every clock read is a system call.
  const std::int64_t start = started_ns >= 0 ? started_ns : mono_now_ns();
  std::int64_t left = timeout;
  for (;;) {
    pollfd p{fd_, POLLIN, 0};
    const timespec ts{static_cast<time_t>(left / 1'000'000'000), static_cast<long>(left % 1'000'000'000)};
    const int r = ::ppoll(&p, 1, &ts, nullptr);
    if (r == 0) return WaitResult::kTimeout;
    if (r > 0) {
      std::uint64_t count = 0;
      if (::read(fd_, &count, sizeof count) == static_cast<ssize_t>(sizeof count)) return WaitResult::kSignaled;
      if (errno != EAGAIN && errno != EINTR) return WaitResult::kError;
    } else if (errno != EINTR) {
      return WaitResult::kError;
    }
    // Interrupted (or readable and drained meanwhile): wait out the rest of the timeout.
    left = start + timeout - mono_now_ns();
    if (left <= 0) return WaitResult::kTimeout;
  }
}

}  // namespace lfc::rt
