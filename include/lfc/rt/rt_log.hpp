#pragma once
// lfc::rt logging that never blocks a real-time thread.
//
// An RT thread owns an RtLogChannel: log() copies the format pointer, up to kMaxLogArgs
// arguments (integers, floating point, bool, and strings copied into the record) and the
// CLOCK_MONOTONIC time into a fixed-size LogRecord and pushes it into the channel's SPSC ring.
// No formatting, no allocation, no lock, no syscall happen on the RT side; when the ring is full
// the line is dropped and counted. A LogDrain thread (not real-time) pops the records, formats
// them with fmt (the same "{}" syntax as spdlog) and hands them to an spdlog logger with their
// original time, and reports the number of dropped lines per channel as a warning.
//
// Why not spdlog's async logger: its front end formats the message into a heap buffer in the
// calling thread before queueing (fmt::memory_buffer growth, std::string for the payload), so an
// RT thread would allocate; the ring moves formatting to the drain thread. See docs/runtime.md.
//
// Threading: one RT (producer) thread per channel; one LogDrain consumes any number of channels.
// The format must be a string literal (its pointer is kept until the drain formats it).

#include <spdlog/logger.h>

#include <array>
#include <atomic>
#include <bit>
#include <condition_variable>
#include <cstdint>
#include <cstring>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <thread>
#include <type_traits>
#include <vector>

#include "lfc/common/clock.hpp"
#include "lfc/rt/spsc_queue.hpp"

namespace lfc::rt {

enum class LogLevel : std::uint8_t { kDebug, kInfo, kWarn, kError };

inline constexpr std::size_t kMaxLogArgs = 6;
inline constexpr std::size_t kLogTextBytes = 96;

struct LogArg {
  enum class Kind : std::uint8_t { kI64, kU64, kF64, kBool, kText };
  Kind kind = Kind::kI64;
  std::uint64_t bits = 0;  // the value's bits; kText: (offset << 16) | length into LogRecord::text
};

struct LogRecord {
  std::int64_t stamp_ns = 0;
  const char* format = "";
  LogLevel level = LogLevel::kInfo;
  std::uint8_t arg_count = 0;
  std::uint8_t text_used = 0;
  bool truncated = false;  // too many arguments or string bytes: the excess was cut
  std::array<LogArg, kMaxLogArgs> args{};
  std::array<char, kLogTextBytes> text{};
};

class RtLogChannel {
 public:
  static constexpr std::size_t kCapacity = 256;

  /// `name` tags every line ("[pos] ..."). Not RT-safe (construct at start-up).
  explicit RtLogChannel(std::string name) : name_(std::move(name)) {}
  RtLogChannel(const RtLogChannel&) = delete;
  RtLogChannel& operator=(const RtLogChannel&) = delete;
  RtLogChannel(RtLogChannel&&) = delete;
  RtLogChannel& operator=(RtLogChannel&&) = delete;
  ~RtLogChannel() = default;

  /// Owner (RT) thread. Queues one line; false when the ring is full (the line is dropped and
  /// counted). Arguments: integers, bool, float/double, const char*, std::string_view.
  /// RT-safe: no allocation, no lock, no syscall.
  template <std::size_t N, typename... Args>
  bool log(LogLevel level, const char (&format)[N], const Args&... args) noexcept {
    LogRecord r;
    r.stamp_ns = mono_now_ns();
    r.format = format;
    r.level = level;
    (add_arg(r, args), ...);
    return queue_.try_push(r);
  }
  template <std::size_t N, typename... Args>
  bool info(const char (&format)[N], const Args&... args) noexcept { return log(LogLevel::kInfo, format, args...); }
  template <std::size_t N, typename... Args>
  bool warn(const char (&format)[N], const Args&... args) noexcept { return log(LogLevel::kWarn, format, args...); }
  template <std::size_t N, typename... Args>
  bool error(const char (&format)[N], const Args&... args) noexcept { return log(LogLevel::kError, format, args...); }

  /// Drain thread only. RT-safe.
  bool pop(LogRecord& out) noexcept { return queue_.try_pop(out); }
  /// Lines dropped because the ring was full. Any thread.
  [[nodiscard]] std::uint64_t dropped() const noexcept { return queue_.dropped(); }
  [[nodiscard]] const std::string& name() const noexcept { return name_; }

 private:
  template <typename T>
  static void add_arg(LogRecord& r, const T& v) noexcept {
    if (r.arg_count == kMaxLogArgs) {
      r.truncated = true;
      return;
    }
    LogArg& a = r.args[r.arg_count++];
    using D = std::decay_t<T>;
    if constexpr (std::is_same_v<D, bool>) {
      a.kind = LogArg::Kind::kBool;
      a.bits = v ? 1 : 0;
    } else if constexpr (std::is_integral_v<D> && std::is_signed_v<D>) {
      a.kind = LogArg::Kind::kI64;
      a.bits = static_cast<std::uint64_t>(static_cast<std::int64_t>(v));
    } else if constexpr (std::is_integral_v<D>) {
      a.kind = LogArg::Kind::kU64;
      a.bits = static_cast<std::uint64_t>(v);
    } else if constexpr (std::is_floating_point_v<D>) {
      a.kind = LogArg::Kind::kF64;
      a.bits = std::bit_cast<std::uint64_t>(static_cast<double>(v));
    } else if constexpr (std::is_convertible_v<const T&, std::string_view>) {
      add_text(r, a, std::string_view(v));
    } else {
      static_assert(std::is_arithmetic_v<D>, "RtLogChannel::log: unsupported argument type");
    }
  }
  static void add_text(LogRecord& r, LogArg& a, std::string_view s) noexcept {
    const std::size_t room = kLogTextBytes - r.text_used;
    const std::size_t len = s.size() < room ? s.size() : room;
    if (len < s.size()) r.truncated = true;
    if (len > 0) std::memcpy(r.text.data() + r.text_used, s.data(), len);
    a.kind = LogArg::Kind::kText;
    a.bits = (static_cast<std::uint64_t>(r.text_used) << 16) | len;
    r.text_used = static_cast<std::uint8_t>(r.text_used + len);
  }

  std::string name_;
  SpscQueue<LogRecord, kCapacity> queue_;
};

/// Formats a record the way the drain does ("" args become their values; a bad format string
/// gives "(bad log format '...')"). Not RT-safe.
std::string format_record(const LogRecord& r);

/// The non-RT thread that empties RtLogChannels into an spdlog logger.
class LogDrain {
 public:
  /// `logger` receives every line; `poll_period_ns` is how often the rings are emptied.
  /// Not RT-safe.
  explicit LogDrain(std::shared_ptr<spdlog::logger> logger, std::int64_t poll_period_ns = 10'000'000);
  ~LogDrain();
  LogDrain(const LogDrain&) = delete;
  LogDrain& operator=(const LogDrain&) = delete;
  LogDrain(LogDrain&&) = delete;
  LogDrain& operator=(LogDrain&&) = delete;

  /// Before start(): adds a channel (must outlive the drain).
  void add(RtLogChannel& channel);
  /// Starts the drain thread.
  void start();
  /// Stops the thread after a last drain_once(). Idempotent.
  void stop();
  /// Empties every channel once and reports new drops; returns the lines written. Call either
  /// from the drain thread (start()) or by hand (tests), not both.
  std::size_t drain_once();
  /// Lines dropped over all channels, as last reported.
  [[nodiscard]] std::uint64_t dropped_reported() const noexcept { return dropped_reported_.load(); }

 private:
  struct Source {
    RtLogChannel* channel;
    std::uint64_t reported_drops;
  };
  std::shared_ptr<spdlog::logger> logger_;
  std::int64_t poll_period_ns_;
  std::vector<Source> sources_;
  std::thread thread_;
  std::mutex mutex_;
  std::condition_variable cv_;
  bool stopping_ = false;
  std::atomic<std::uint64_t> dropped_reported_{0};
};

}  // namespace lfc::rt
