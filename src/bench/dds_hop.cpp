#include "dds_hop.hpp"

#include "lfc/common/clock.hpp"

#include <cerrno>
#include <cstdio>
#include <ctime>
#include <poll.h>
#include <unistd.h>
#include <vector>

namespace lfc::bench {

namespace {
constexpr std::int64_t kNsPerS = 1'000'000'000;

// Reads every pending command character from stdin without blocking. Returns false on 'q'/EOF.
bool poll_commands(bool& publishing) {
  for (;;) {
    pollfd pfd{STDIN_FILENO, POLLIN, 0};
    const int r = ::poll(&pfd, 1, 0);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) return true;
    char c = 0;
    const ssize_t n = ::read(STDIN_FILENO, &c, 1);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0 || c == 'q') return false;
    if (c == 'r') publishing = true;
    if (c == 'p') publishing = false;
  }
}
}  // namespace

int run_publisher(const PublisherArgs& args) {
  dds::Participant participant(args.domain_id, args.qos_file, nullptr, args.enclave);
  dds::Writer<geometry_msgs::msg::PoseStampedPubSubType> writer(participant, args.topic, dds::QosClass::Stream);
  if (!writer.wait_for_readers(1, args.match_timeout_ms)) {
    std::fprintf(stderr, "lfc-bench publish: no reader matched on %s within %d ms\n", args.topic.c_str(),
                 args.match_timeout_ms);
    return 1;
  }
  geometry_msgs::msg::PoseStamped msg;
  msg.header().frame_id("world");
  msg.pose().orientation().w(1.0);
  msg.pose().position().z(1.0);
  const auto period_ns = static_cast<std::int64_t>(1e9 / args.rate_hz);
  bool publishing = !args.start_paused;
  std::uint64_t sent = 0;
  std::vector<std::int64_t> stamps;
  if (args.log_stamps) stamps.reserve(std::size_t{1} << 22);
  timespec next{};
  ::clock_gettime(CLOCK_MONOTONIC, &next);
  for (;;) {
    if (!poll_commands(publishing)) break;
    if (publishing) {
      const std::int64_t now = lfc::realtime_now_ns();
      msg.header().stamp().sec(static_cast<std::int32_t>(now / kNsPerS));
      msg.header().stamp().nanosec(static_cast<std::uint32_t>(now % kNsPerS));
      msg.pose().position().x(static_cast<double>(sent % 1000) * 1e-4);  // small moves: never a "jump"
      if (writer.write(msg)) {
        ++sent;
        if (args.log_stamps && stamps.size() < stamps.capacity()) stamps.push_back(now);
      }
    }
    next.tv_nsec += period_ns;
    while (next.tv_nsec >= kNsPerS) {
      next.tv_nsec -= kNsPerS;
      ++next.tv_sec;
    }
    while (::clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr) == EINTR) {
    }
  }
  for (const std::int64_t s : stamps) std::printf("s %lld\n", static_cast<long long>(s));
  std::printf("sent %llu\n", static_cast<unsigned long long>(sent));
  return 0;
}

rt::ThreadConfig HopSubscriber::event_mode(rt::ThreadConfig c) {
  c.name = "hop_subscriber";
  c.mode = rt::RunMode::kEvent;
  return c;
}

HopSubscriber::HopSubscriber(dds::Participant& p, const std::string& topic, const rt::ThreadConfig& thread,
                             std::int64_t limit_us)
    : reader_(p, topic, dds::QosClass::Stream),
      hist_(limit_us),
      waiter_(reader_.get()),
      thread_(event_mode(thread), rt::WaitingBody{[this](rt::CycleContext& ctx, std::int64_t timeout) { cycle(ctx, timeout); },
                                                  [this] { waiter_.wake(); }}) {
  sample_.header().frame_id().reserve(64);
}

HopSubscriber::~HopSubscriber() {
  stop();
}

void HopSubscriber::start() {
  waiter_.clear_wake();
  thread_.start();
}

void HopSubscriber::stop() noexcept { thread_.stop(); }

void HopSubscriber::cycle(rt::CycleContext& ctx, std::int64_t timeout_ns) noexcept {
  const std::int64_t wait_start = lfc::mono_now_ns();
  const dds::SampleWaiter::Wake w = waiter_.wait(timeout_ns);
  const bool woke = w == dds::SampleWaiter::Wake::Data || w == dds::SampleWaiter::Wake::Woken;
  ctx.woke_ns = lfc::mono_now_ns();
  ctx.planned_ns = woke ? ctx.woke_ns : wait_start + timeout_ns;
  ctx.event_timeout = !woke;
  eprosima::fastdds::dds::SampleInfo info;
  while (reader_.take(sample_, info)) {
    const std::int64_t now = lfc::realtime_now_ns();
    received_.fetch_add(1, std::memory_order_relaxed);
    if (!recording_.load(std::memory_order_acquire)) continue;
    const std::int64_t sent = static_cast<std::int64_t>(sample_.header().stamp().sec()) * kNsPerS +
                              static_cast<std::int64_t>(sample_.header().stamp().nanosec());
    hist_.add_ns(now - sent);
  }
}

}  // namespace lfc::bench
