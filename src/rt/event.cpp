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

WaitResult Event::wait_for(std::int64_t timeout_ns) noexcept {
  const std::int64_t deadline = mono_now_ns() + (timeout_ns < 0 ? 0 : timeout_ns);
  for (;;) {
    std::uint64_t count = 0;
    if (::read(fd_, &count, sizeof count) == static_cast<ssize_t>(sizeof count)) return WaitResult::kSignaled;
    if (errno != EAGAIN && errno != EINTR) return WaitResult::kError;
    const std::int64_t left = deadline - mono_now_ns();
    if (left <= 0) return WaitResult::kTimeout;
    pollfd p{fd_, POLLIN, 0};
    const timespec ts{static_cast<time_t>(left / 1'000'000'000), static_cast<long>(left % 1'000'000'000)};
    const int r = ::ppoll(&p, 1, &ts, nullptr);
    if (r < 0 && errno != EINTR) return WaitResult::kError;
    // r == 0 (timeout) or readable or EINTR: loop re-reads and re-checks the time.
  }
}

}  // namespace lfc::rt
