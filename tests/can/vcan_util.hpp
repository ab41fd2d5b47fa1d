#pragma once
// Helpers for the vcan tests (label vcan): shell commands, and a background capture (candump,
// lfc-can dump) that is known to be listening before a test sends, because the guest's one
// slow CPU can take seconds to start a program.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/types.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>
#include <vector>

#include "lfc/can/socketcan.hpp"

namespace lfc::can::test {

/// Runs `cmd` with /bin/sh and returns its standard output.
inline std::string run(const std::string& cmd) {
  std::array<char, 512> buf{};
  std::string out;
  FILE* p = ::popen(cmd.c_str(), "r");
  if (p == nullptr) return out;
  while (std::fgets(buf.data(), static_cast<int>(buf.size()), p) != nullptr) out += buf.data();
  ::pclose(p);
  return out;
}

inline std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::size_t pos = 0;
  while (pos < text.size()) {
    std::size_t nl = text.find('\n', pos);
    if (nl == std::string::npos) nl = text.size();
    if (nl > pos) out.push_back(text.substr(pos, nl - pos));
    pos = nl + 1;
  }
  return out;
}

inline std::string read_file(const std::string& path) {
  std::ifstream f(path);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

inline std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}

/// A command running in the background with stdout and stderr in files, stopped (SIGTERM to
/// its own pid) by stop() or the destructor.
class Capture {
 public:
  Capture(const std::string& name, const std::string& cmd)
      : out_(::testing::TempDir() + name + ".out"), err_(::testing::TempDir() + name + ".err"),
        pid_file_(::testing::TempDir() + name + ".pid") {
    // Stale files from an earlier run must not look like a started capture.
    std::remove(out_.c_str());
    std::remove(err_.c_str());
    std::remove(pid_file_.c_str());
    const std::string sh = "sh -c 'echo $$ > " + pid_file_ + "; exec timeout 60 stdbuf -oL -eL " + cmd + " > " + out_ +
                           " 2> " + err_ + "' &";
    (void)std::system(sh.c_str());
  }
  ~Capture() { stop(); }
  Capture(const Capture&) = delete;
  Capture& operator=(const Capture&) = delete;

  /// Sends an 11-bit sync frame (ID 0x7FF) every 100 ms until `marker` shows up in the
  /// capture's stdout or stderr; false after `timeout_ms`.
  bool wait_listening(Socket& sender, const std::string& marker, int timeout_ms = 20000) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
    Frame sync;
    sync.extended = false;
    sync.id = 0x7FF;
    sync.len = 0;
    while (std::chrono::steady_clock::now() < end) {
      (void)sender.send(sync);
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      if (out().find(marker) != std::string::npos || err().find(marker) != std::string::npos) {
        std::this_thread::sleep_for(std::chrono::milliseconds(200));  // let the last syncs drain
        return true;
      }
    }
    return false;
  }
  /// Waits until stdout holds `n` occurrences of `what`.
  bool wait_for(const std::string& what, std::size_t n, int timeout_ms = 20000) const {
    const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
    while (std::chrono::steady_clock::now() < end) {
      if (count(out(), what) >= n) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    return false;
  }
  void stop() {
    const std::string pid = read_file(pid_file_);
    if (!pid.empty()) {
      const long p = std::strtol(pid.c_str(), nullptr, 10);
      if (p > 1) ::kill(static_cast<pid_t>(p), SIGTERM);
      std::remove(pid_file_.c_str());
    }
  }
  [[nodiscard]] std::string out() const { return read_file(out_); }
  [[nodiscard]] std::string err() const { return read_file(err_); }
  [[nodiscard]] const std::string& out_path() const { return out_; }

 private:
  std::string out_, err_, pid_file_;
};

}  // namespace lfc::can::test
