// SdNotifier against a real unix datagram socket standing in for systemd.
#include "lfc/lfcd/sd_notify.hpp"

#include <gtest/gtest.h>

#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>

namespace lfc::lfcd {
namespace {

class FakeManager {
 public:
  explicit FakeManager(bool abstract) {
    fd_ = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    name_ = "lfc-notify-test-" + std::to_string(::getpid());
    socklen_t len = 0;
    if (abstract) {
      std::memcpy(addr.sun_path + 1, name_.data(), name_.size());
      len = static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + 1 + name_.size());
      env_ = "@" + name_;
    } else {
      env_ = "/tmp/" + name_;
      ::unlink(env_.c_str());
      std::memcpy(addr.sun_path, env_.data(), env_.size());
      len = static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + env_.size());
      path_ = env_;
    }
    if (::bind(fd_, reinterpret_cast<sockaddr*>(&addr), len) != 0) throw std::runtime_error("bind");
    ::setenv("NOTIFY_SOCKET", env_.c_str(), 1);
  }
  ~FakeManager() {
    ::close(fd_);
    if (!path_.empty()) ::unlink(path_.c_str());
    ::unsetenv("NOTIFY_SOCKET");
  }
  std::string receive() const {
    char buf[256];
    const ssize_t n = ::recv(fd_, buf, sizeof buf, MSG_DONTWAIT);
    return n > 0 ? std::string(buf, static_cast<std::size_t>(n)) : std::string();
  }

 private:
  int fd_ = -1;
  std::string name_, env_, path_;
};

TEST(SdNotify, NoSocketIsANoOp) {
  ::unsetenv("NOTIFY_SOCKET");
  SdNotifier n;
  EXPECT_FALSE(n.enabled());
  EXPECT_TRUE(n.ready());
}

TEST(SdNotify, ReadyWatchdogStoppingOnAPathSocket) {
  FakeManager m(false);
  SdNotifier n;
  ASSERT_TRUE(n.enabled());
  EXPECT_TRUE(n.ready());
  EXPECT_EQ(m.receive(), "READY=1");
  EXPECT_TRUE(n.watchdog());
  EXPECT_EQ(m.receive(), "WATCHDOG=1");
  EXPECT_TRUE(n.send("STATUS=flying"));
  EXPECT_EQ(m.receive(), "STATUS=flying");
  EXPECT_TRUE(n.stopping());
  EXPECT_EQ(m.receive(), "STOPPING=1");
}

TEST(SdNotify, AbstractNamespaceSocket) {
  FakeManager m(true);
  SdNotifier n;
  EXPECT_TRUE(n.ready());
  EXPECT_EQ(m.receive(), "READY=1");
}

TEST(SdNotify, WatchdogIntervalOnlyForOurPid) {
  ::unsetenv("NOTIFY_SOCKET");
  ::setenv("WATCHDOG_USEC", "2000000", 1);
  ::setenv("WATCHDOG_PID", std::to_string(::getpid()).c_str(), 1);
  EXPECT_EQ(SdNotifier().watchdog_interval_us(), 2000000);
  ::setenv("WATCHDOG_PID", "1", 1);
  EXPECT_EQ(SdNotifier().watchdog_interval_us(), 0);
  ::unsetenv("WATCHDOG_PID");
  ::setenv("WATCHDOG_USEC", "garbage", 1);
  EXPECT_EQ(SdNotifier().watchdog_interval_us(), 0);
  ::unsetenv("WATCHDOG_USEC");
}

TEST(SdNotify, MalformedSocketNameIsAStartupError) {
  ::setenv("NOTIFY_SOCKET", "relative/path", 1);
  try {
    SdNotifier n;
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "NOTIFY_SOCKET: 'relative/path' is neither an absolute path nor an abstract '@' name");
  }
  ::unsetenv("NOTIFY_SOCKET");
}

TEST(SdNotify, UnreachableManagerReportsFailure) {
  ::setenv("NOTIFY_SOCKET", "/tmp/lfc-no-such-notify-socket", 1);
  SdNotifier n;
  EXPECT_FALSE(n.ready());
  ::unsetenv("NOTIFY_SOCKET");
}

}  // namespace
}  // namespace lfc::lfcd
