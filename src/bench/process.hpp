#pragma once
// lfc::bench::Child: a child process the benchmark starts (the DDS publisher, cyclictest,
// stress-ng, lfcd), owned RAII: the destructor sends SIGTERM and reaps it. Optionally its stdin
// is a pipe the parent writes control lines to, and its stdout goes to a file.
// Plus the /proc readings the report needs (CPU time, resident memory).
//
// Not RT-safe (fork/exec, waitpid); used by the orchestrator thread only.

#include <cstdint>
#include <optional>
#include <string>
#include <sys/types.h>
#include <vector>

namespace lfc::bench {

struct ChildOptions {
  bool stdin_pipe = false;       // parent writes to the child's stdin with send()
  std::string stdout_file;       // empty: inherit the parent's stdout
  bool quiet_stderr = false;     // stderr to /dev/null
  bool stderr_to_file = false;   // stderr into stdout_file too (a program that logs to stderr)
};

class Child {
 public:
  /// Starts argv[0] (searched in PATH) with argv. Throws std::runtime_error naming the program
  /// and errno's text when fork or the pipe fails; a failed exec ends the child with status 127.
  Child(const std::vector<std::string>& argv, const ChildOptions& options = {});
  ~Child();
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;
  Child(Child&&) = delete;
  Child& operator=(Child&&) = delete;

  /// Writes `text` to the child's stdin pipe (retries on EINTR). False when the pipe is closed.
  bool send(const std::string& text) noexcept;
  /// Waits up to timeout_ms for the child to end; the exit status (as from waitpid) or nullopt.
  std::optional<int> wait_for(int timeout_ms) noexcept;
  /// Sends `sig`, waits up to timeout_ms, then SIGKILL. Returns the wait status.
  int stop(int sig, int timeout_ms) noexcept;
  [[nodiscard]] pid_t pid() const noexcept { return pid_; }
  [[nodiscard]] bool running() const noexcept { return !status_.has_value(); }
  [[nodiscard]] const std::string& program() const noexcept { return program_; }

 private:
  std::string program_;
  pid_t pid_ = -1;
  int stdin_fd_ = -1;
  std::optional<int> status_;
};

/// utime + stime of a process in seconds (/proc/<pid>/stat), nullopt when unreadable.
std::optional<double> process_cpu_s(pid_t pid);
/// VmRSS and VmHWM (peak) of a process in MiB (/proc/<pid>/status), nullopt when unreadable.
struct MemoryMiB {
  double rss = 0.0;
  double peak_rss = 0.0;
};
std::optional<MemoryMiB> process_memory(pid_t pid);
/// Whether `program` is an executable found in PATH.
bool program_in_path(const std::string& program);
/// Describes a waitpid status: "exit 0", "signal 9".
std::string describe_status(int status);

}  // namespace lfc::bench
