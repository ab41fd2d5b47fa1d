#include "lfc/lfcd/sd_notify.hpp"

#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

namespace lfc::lfcd {

SdNotifier::SdNotifier() {
  const char* socket_path = std::getenv("NOTIFY_SOCKET");
  if (socket_path != nullptr && socket_path[0] != '\0') {
    address_ = socket_path;
    if (address_[0] != '/' && address_[0] != '@') {
      throw std::runtime_error("NOTIFY_SOCKET: '" + address_ + "' is neither an absolute path nor an abstract '@' name");
    }
    if (address_.size() >= sizeof(sockaddr_un::sun_path)) {
      throw std::runtime_error("NOTIFY_SOCKET: '" + address_ + "' is longer than a unix socket path may be");
    }
    if (address_[0] == '@') address_[0] = '\0';
    fd_ = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    if (fd_ < 0) throw std::runtime_error(std::string("NOTIFY_SOCKET: socket(): ") + std::strerror(errno));
  }
  const char* usec = std::getenv("WATCHDOG_USEC");
  const char* pid = std::getenv("WATCHDOG_PID");
  const bool for_us = pid == nullptr || std::strtol(pid, nullptr, 10) == static_cast<long>(::getpid());
  if (usec != nullptr && for_us) {
    char* end = nullptr;
    const long long v = std::strtoll(usec, &end, 10);
    if (end != usec && *end == '\0' && v > 0) watchdog_us_ = v;
  }
}

SdNotifier::~SdNotifier() {
  if (fd_ >= 0) ::close(fd_);
}

bool SdNotifier::send(std::string_view state) const noexcept {
  if (fd_ < 0) return true;
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  std::memcpy(addr.sun_path, address_.data(), address_.size());
  const auto len = static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + address_.size());
  for (;;) {
    const ssize_t n = ::sendto(fd_, state.data(), state.size(), MSG_NOSIGNAL,
                               reinterpret_cast<const sockaddr*>(&addr), len);
    if (n >= 0) return static_cast<std::size_t>(n) == state.size();
    if (errno != EINTR) return false;
  }
}

}  // namespace lfc::lfcd
