#include <gtest/gtest.h>

#include <spdlog/logger.h>
#include <spdlog/sinks/ringbuffer_sink.h>

#include <memory>
#include <string>
#include <thread>

#include "lfc/rt/rt_log.hpp"
#include "stress_scale.hpp"

using lfc::rt::LogDrain;
using lfc::rt::LogLevel;
using lfc::rt::LogRecord;
using lfc::rt::RtLogChannel;

namespace {

// A drain writing into an in-memory sink the test can read back.
struct Capture {
  explicit Capture(std::size_t capacity = 4096)
      : sink(std::make_shared<spdlog::sinks::ringbuffer_sink_mt>(capacity)),
        logger(std::make_shared<spdlog::logger>("rt-test", sink)) {
    sink->set_pattern("%l %v");
  }
  std::shared_ptr<spdlog::sinks::ringbuffer_sink_mt> sink;
  std::shared_ptr<spdlog::logger> logger;
  std::vector<std::string> lines() { return sink->last_formatted(); }
};

}  // namespace

TEST(RtLog, RecordsCopyArgumentsAndFormatOnTheDrainSide) {
  RtLogChannel ch("pos");
  std::string name = "vehicle1";
  ASSERT_TRUE(ch.warn("x={} y={:.2f} ok={} name={} n={}", -3, 1.5, true, name.c_str(), 42U));
  name = "overwritten";  // the record holds its own copy
  LogRecord r;
  ASSERT_TRUE(ch.pop(r));
  EXPECT_EQ(r.level, LogLevel::kWarn);
  EXPECT_EQ(lfc::rt::format_record(r), "x=-3 y=1.50 ok=true name=vehicle1 n=42");
  EXPECT_GT(r.stamp_ns, 0);
}

TEST(RtLog, TooManyArgumentsOrBytesAreCutAndMarked) {
  RtLogChannel ch("pos");
  const std::string long_text(200, 'a');
  ASSERT_TRUE(ch.info("{}", std::string_view(long_text)));
  ASSERT_TRUE(ch.info("{} {} {} {} {} {}", 1, 2, 3, 4, 5, 6, 7));
  LogRecord r;
  ASSERT_TRUE(ch.pop(r));
  EXPECT_EQ(lfc::rt::format_record(r), std::string(lfc::rt::kLogTextBytes, 'a') + " [truncated]");
  ASSERT_TRUE(ch.pop(r));
  EXPECT_EQ(lfc::rt::format_record(r), "1 2 3 4 5 6 [truncated]");
}

TEST(RtLog, BadFormatDoesNotThrowOnTheDrain) {
  RtLogChannel ch("pos");
  ASSERT_TRUE(ch.info("missing {} {}", 1));
  LogRecord r;
  ASSERT_TRUE(ch.pop(r));
  EXPECT_EQ(lfc::rt::format_record(r).rfind("(bad log format 'missing {} {}'", 0), 0u);
}

TEST(RtLog, DrainWritesTaggedLinesAndReportsDrops) {
  Capture cap;
  RtLogChannel ch("att");
  LogDrain drain(cap.logger);
  drain.add(ch);
  const std::size_t extra = 44;
  std::size_t accepted = 0;
  for (std::size_t i = 0; i < RtLogChannel::kCapacity + extra; ++i) accepted += ch.info("line {}", i) ? 1 : 0;
  EXPECT_EQ(accepted, RtLogChannel::kCapacity);
  EXPECT_EQ(ch.dropped(), extra);
  EXPECT_EQ(drain.drain_once(), RtLogChannel::kCapacity);
  const auto lines = cap.lines();
  ASSERT_EQ(lines.size(), RtLogChannel::kCapacity + 1);
  EXPECT_EQ(lines.front(), "info [att] line 0\n");
  EXPECT_EQ(lines[RtLogChannel::kCapacity - 1], "info [att] line 255\n");
  EXPECT_EQ(lines.back(), "warning [att] rt log ring full: 44 lines dropped (44 in total)\n");
  EXPECT_EQ(drain.dropped_reported(), extra);
  EXPECT_EQ(drain.drain_once(), 0u);  // drops are reported once
  EXPECT_EQ(cap.lines().size(), RtLogChannel::kCapacity + 1);
}

// An RT thread logs while the drain thread runs: every line is either written or counted.
TEST(RtLog, ConcurrentLoggingLosesNothingUncounted) {
  const std::uint64_t n = lfc::rt::test::scaled(20'000);
  Capture cap(n + 1000);
  RtLogChannel ch("rt");
  LogDrain drain(cap.logger, 1'000'000);
  drain.add(ch);
  drain.start();
  std::thread rt([&] {
    for (std::uint64_t i = 0; i < n; ++i) ch.info("cycle {} value {:.3f}", i, static_cast<double>(i) * 0.5);
  });
  rt.join();
  drain.stop();
  std::uint64_t written = 0;
  for (const auto& line : cap.lines()) written += line.rfind("info [rt] cycle ", 0) == 0 ? 1 : 0;
  EXPECT_EQ(written + ch.dropped(), n);
  EXPECT_EQ(drain.dropped_reported(), ch.dropped());
  EXPECT_GT(written, 0u);
}
