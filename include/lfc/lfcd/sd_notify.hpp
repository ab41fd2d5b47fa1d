#pragma once
// lfc::lfcd::SdNotifier: systemd's readiness and watchdog protocol, without libsystemd.
//
// The protocol (sd_notify(3)): the service manager puts a unix datagram socket path in
// $NOTIFY_SOCKET ('@' prefix = abstract namespace); the service sends newline-separated
// "KEY=VALUE" datagrams to it: READY=1 once started, WATCHDOG=1 at least every $WATCHDOG_USEC
// (when $WATCHDOG_PID is unset or ours), STOPPING=1 on shutdown, STATUS=... free text.
// Without $NOTIFY_SOCKET (started by hand, in tests) every call is a successful no-op.
//
// Threading: construct and use from one non-real-time thread (the supervisor). send() is one
// sendto() on an already open socket, no allocation: cheap, but not meant for RT loops.
// Errors: the constructor throws std::runtime_error on a malformed $NOTIFY_SOCKET; send()
// returns false (errno kept) when the datagram could not be delivered.

#include <cstdint>
#include <string>
#include <string_view>

namespace lfc::lfcd {

class SdNotifier {
 public:
  /// Reads $NOTIFY_SOCKET, $WATCHDOG_USEC and $WATCHDOG_PID from the environment.
  SdNotifier();
  ~SdNotifier();
  SdNotifier(const SdNotifier&) = delete;
  SdNotifier& operator=(const SdNotifier&) = delete;
  SdNotifier(SdNotifier&&) = delete;
  SdNotifier& operator=(SdNotifier&&) = delete;

  /// True when a service manager listens.
  [[nodiscard]] bool enabled() const noexcept { return fd_ >= 0; }
  /// The watchdog interval asked for, 0 when none. Send WATCHDOG=1 at half of it.
  [[nodiscard]] std::int64_t watchdog_interval_us() const noexcept { return watchdog_us_; }

  /// Sends a raw state string such as "READY=1\nSTATUS=flying". Retries on EINTR.
  bool send(std::string_view state) const noexcept;
  bool ready() const noexcept { return send("READY=1"); }
  bool watchdog() const noexcept { return send("WATCHDOG=1"); }
  bool stopping() const noexcept { return send("STOPPING=1"); }

 private:
  int fd_ = -1;
  std::string address_;  ///< sockaddr_un.sun_path bytes (leading '\0' for abstract)
  std::int64_t watchdog_us_ = 0;
};

}  // namespace lfc::lfcd
