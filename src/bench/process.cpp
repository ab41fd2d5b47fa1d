#include "process.hpp"

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <sys/stat.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

namespace lfc::bench {

Child::Child(const std::vector<std::string>& argv, const ChildOptions& options) {
  if (argv.empty()) throw std::invalid_argument("Child: empty command line");
  program_ = argv[0];
  int pipe_fds[2] = {-1, -1};
  if (options.stdin_pipe && ::pipe2(pipe_fds, O_CLOEXEC) != 0) {
    throw std::runtime_error("cannot start " + program_ + ": pipe: " + std::strerror(errno));
  }
  std::vector<char*> args;
  args.reserve(argv.size() + 1);
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_ = ::fork();
  if (pid_ < 0) {
    const int err = errno;
    if (options.stdin_pipe) {
      ::close(pipe_fds[0]);
      ::close(pipe_fds[1]);
    }
    throw std::runtime_error("cannot start " + program_ + ": fork: " + std::strerror(err));
  }
  if (pid_ == 0) {
    // Child: only async-signal-safe calls until exec.
    if (options.stdin_pipe) ::dup2(pipe_fds[0], STDIN_FILENO);
    if (!options.stdout_file.empty()) {
      const int fd = ::open(options.stdout_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (fd >= 0) ::dup2(fd, STDOUT_FILENO);
      if (fd >= 0 && options.stderr_to_file) ::dup2(fd, STDERR_FILENO);
    }
    if (options.quiet_stderr) {
      const int fd = ::open("/dev/null", O_WRONLY);
      if (fd >= 0) ::dup2(fd, STDERR_FILENO);
    }
    sigset_t none;
    sigemptyset(&none);
    ::sigprocmask(SIG_SETMASK, &none, nullptr);
    ::execvp(args[0], args.data());
    ::_exit(127);
  }
  if (options.stdin_pipe) {
    ::close(pipe_fds[0]);
    stdin_fd_ = pipe_fds[1];
  }
}

Child::~Child() {
  if (running()) (void)stop(SIGTERM, 2000);
  if (stdin_fd_ >= 0) ::close(stdin_fd_);
}

bool Child::send(const std::string& text) noexcept {
  if (stdin_fd_ < 0) return false;
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(stdin_fd_, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    done += static_cast<std::size_t>(n);
  }
  return true;
}

std::optional<int> Child::wait_for(int timeout_ms) noexcept {
  if (status_) return status_;
  const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
  for (;;) {
    int st = 0;
    const pid_t r = ::waitpid(pid_, &st, WNOHANG);
    if (r == pid_) {
      status_ = st;
      return status_;
    }
    if (r < 0 && errno != EINTR) {
      status_ = 0;
      return status_;
    }
    if (std::chrono::steady_clock::now() >= until) return std::nullopt;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

int Child::stop(int sig, int timeout_ms) noexcept {
  if (status_) return *status_;
  ::kill(pid_, sig);
  if (auto st = wait_for(timeout_ms)) return *st;
  ::kill(pid_, SIGKILL);
  if (auto st = wait_for(2000)) return *st;
  return -1;
}

std::optional<double> process_cpu_s(pid_t pid) {
  std::ifstream f("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (!f || !std::getline(f, line)) return std::nullopt;
  // The command name is in parentheses and may hold spaces: fields count from the last ')'.
  const auto close = line.rfind(')');
  if (close == std::string::npos) return std::nullopt;
  std::istringstream in(line.substr(close + 2));
  std::string field;
  double utime = 0, stime = 0;
  for (int i = 3; i <= 15 && in >> field; ++i) {
    if (i == 14) utime = std::stod(field);
    if (i == 15) stime = std::stod(field);
  }
  if (!in) return std::nullopt;
  return (utime + stime) / static_cast<double>(::sysconf(_SC_CLK_TCK));
}

std::optional<MemoryMiB> process_memory(pid_t pid) {
  std::ifstream f("/proc/" + std::to_string(pid) + "/status");
  if (!f) return std::nullopt;
  MemoryMiB m;
  bool seen = false;
  std::string key;
  while (f >> key) {
    if (key == "VmRSS:" || key == "VmHWM:") {
      double kib = 0;
      f >> kib;
      (key == "VmRSS:" ? m.rss : m.peak_rss) = kib / 1024.0;
      seen = true;
    }
    f.ignore(1 << 20, '\n');
  }
  if (!seen) return std::nullopt;
  return m;
}

bool program_in_path(const std::string& program) {
  if (program.find('/') != std::string::npos) return ::access(program.c_str(), X_OK) == 0;
  const char* path = std::getenv("PATH");
  std::istringstream dirs(path ? path : "/usr/bin:/bin");
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    if (!dir.empty() && ::access((dir + "/" + program).c_str(), X_OK) == 0) return true;
  }
  return false;
}

std::string describe_status(int status) {
  if (WIFEXITED(status)) return "exit " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return "signal " + std::to_string(WTERMSIG(status));
  return "status " + std::to_string(status);
}

}  // namespace lfc::bench
