#include "lfc/rt/rt_log.hpp"

#include <fmt/args.h>
#include <fmt/format.h>

#include <chrono>

namespace lfc::rt {

namespace {

spdlog::level::level_enum to_spdlog(LogLevel l) {
  switch (l) {
    case LogLevel::kDebug: return spdlog::level::debug;
    case LogLevel::kInfo: return spdlog::level::info;
    case LogLevel::kWarn: return spdlog::level::warn;
    case LogLevel::kError: return spdlog::level::err;
  }
  return spdlog::level::info;
}

}  // namespace

std::string format_record(const LogRecord& r) {
  fmt::dynamic_format_arg_store<fmt::format_context> store;
  for (std::size_t i = 0; i < r.arg_count; ++i) {
    const LogArg& a = r.args[i];
    switch (a.kind) {
      case LogArg::Kind::kI64: store.push_back(static_cast<std::int64_t>(a.bits)); break;
      case LogArg::Kind::kU64: store.push_back(a.bits); break;
      case LogArg::Kind::kF64: store.push_back(std::bit_cast<double>(a.bits)); break;
      case LogArg::Kind::kBool: store.push_back(a.bits != 0); break;
      case LogArg::Kind::kText: {
        const std::size_t off = (a.bits >> 16) & 0xFFFF;
        const std::size_t len = a.bits & 0xFFFF;
        store.push_back(std::string(r.text.data() + off, len));
        break;
      }
    }
  }
  std::string out;
  try {
    out = fmt::vformat(fmt::string_view(r.format), store);
  } catch (const fmt::format_error& e) {
    out = std::string("(bad log format '") + r.format + "': " + e.what() + ")";
  }
  if (r.truncated) out += " [truncated]";
  return out;
}

LogDrain::LogDrain(std::shared_ptr<spdlog::logger> logger, std::int64_t poll_period_ns)
    : logger_(std::move(logger)), poll_period_ns_(poll_period_ns) {
  if (!logger_) throw std::invalid_argument("lfc::rt::LogDrain: null logger");
  if (poll_period_ns_ <= 0) throw std::invalid_argument("lfc::rt::LogDrain: poll_period_ns must be > 0");
}

LogDrain::~LogDrain() { stop(); }

void LogDrain::add(RtLogChannel& channel) {
  if (thread_.joinable()) throw std::logic_error("lfc::rt::LogDrain::add after start()");
  sources_.push_back(Source{&channel, 0});
}

void LogDrain::start() {
  if (thread_.joinable()) return;
  thread_ = std::thread([this] {
    std::unique_lock lock(mutex_);
    while (!stopping_) {
      lock.unlock();
      drain_once();
      lock.lock();
      cv_.wait_for(lock, std::chrono::nanoseconds(poll_period_ns_), [this] { return stopping_; });
    }
  });
}

void LogDrain::stop() {
  if (thread_.joinable()) {
    {
      const std::lock_guard lock(mutex_);
      stopping_ = true;
    }
    cv_.notify_all();
    thread_.join();
  }
  drain_once();
  logger_->flush();
}

std::size_t LogDrain::drain_once() {
  // CLOCK_MONOTONIC stamps become wall-clock times for the log, with the offset of this moment.
  const std::int64_t offset_ns = realtime_now_ns() - mono_now_ns();
  std::size_t written = 0;
  LogRecord r;
  for (Source& s : sources_) {
    while (s.channel->pop(r)) {
      const spdlog::log_clock::time_point t{std::chrono::duration_cast<spdlog::log_clock::duration>(
          std::chrono::nanoseconds(r.stamp_ns + offset_ns))};
      logger_->log(t, spdlog::source_loc{}, to_spdlog(r.level),
                   fmt::format("[{}] {}", s.channel->name(), format_record(r)));
      ++written;
    }
    const std::uint64_t drops = s.channel->dropped();
    if (drops > s.reported_drops) {
      logger_->warn("[{}] rt log ring full: {} lines dropped ({} in total)", s.channel->name(),
                    drops - s.reported_drops, drops);
      dropped_reported_.fetch_add(drops - s.reported_drops);
      s.reported_drops = drops;
    }
  }
  return written;
}

}  // namespace lfc::rt
