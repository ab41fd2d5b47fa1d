// lfc-topic hz: rate, interval extremes, jitter.
#include "topic.hpp"

namespace lfc::topic {

int cmd_hz(Context& c, Args& a) {
  const std::string topic = a.pop_front("TOPIC");
  const double duration = a.number("--duration", 0, 0, 1e9);
  const double window = a.number("--window", 2.0, 0.1, 60);
  Subscription sub(c, topic, a);
  GenericReader& r = *sub.reader;
  lfc::mocap::RateMonitor rate(1e-3, 1e6, window);
  const std::int64_t start = lfc::mono_now_ns();
  std::int64_t next_print = start + 1'000'000'000;
  std::uint64_t total = 0;
  while (!g_stop) {
    const std::int64_t now = lfc::mono_now_ns();
    if (duration > 0 && static_cast<double>(now - start) * 1e-9 >= duration) break;
    if (sub.wait(0.05)) {
      while (r.reader.take_untyped(r.sample.get(), r.info)) {
        rate.record(lfc::mono_now_ns());
        ++total;
      }
    }
    if (lfc::mono_now_ns() >= next_print) {
      next_print += 1'000'000'000;
      const auto st = rate.stats(lfc::mono_now_ns());
      std::printf("%s: rate %.3f Hz  min %.3f ms  max %.3f ms  jitter %.3f ms  window %zu  total %llu\n",
                  topic.c_str(), st.rate_hz, st.min_interval_s * 1e3, st.max_interval_s * 1e3, st.jitter_s * 1e3,
                  st.samples, static_cast<unsigned long long>(total));
      std::fflush(stdout);
    }
  }
  return total > 0 ? kOk : kFailed;
}

}  // namespace lfc::topic
