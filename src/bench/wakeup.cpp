#include "wakeup.hpp"

#include <chrono>
#include <thread>

namespace lfc::bench {

LoopProbe::LoopProbe(std::string loop_name, const rt::ThreadConfig& daemon_thread, std::int64_t interval,
                     std::int64_t limit_us)
    : name(std::move(loop_name)), thread(daemon_thread), interval_us(interval), rt_hist(limit_us),
      cyclictest_hist(limit_us) {
  thread.name = ("b-" + thread.name).substr(0, 15);
  thread.mode = rt::RunMode::kPeriodic;
  thread.period_ns = interval_us * 1000;
  thread.deadline_ns = thread.period_ns;
  thread.event_timeout_ns = 0;
  thread.input_max_age_ns = 0;
  thread.validate();
}

void run_rt_slice(std::vector<std::unique_ptr<LoopProbe>>& probes, std::int64_t slice_ns) {
  std::vector<std::unique_ptr<rt::RtThread>> threads;
  threads.reserve(probes.size());
  for (auto& p : probes) {
    UsHistogram* hist = &p->rt_hist;
    threads.push_back(std::make_unique<rt::RtThread>(p->thread, [hist](rt::CycleContext& c) {
      if (c.index > 0) hist->add_ns(c.woke_ns - c.planned_ns);
    }));
  }
  for (auto& t : threads) t->start();
  std::this_thread::sleep_for(std::chrono::nanoseconds(slice_ns));
  for (std::size_t i = 0; i < threads.size(); ++i) {
    threads[i]->stop();
    probes[i]->got_fifo = probes[i]->got_fifo && threads[i]->got_fifo();
    probes[i]->overruns += threads[i]->monitor().snapshot().overruns;
  }
}

}  // namespace lfc::bench
