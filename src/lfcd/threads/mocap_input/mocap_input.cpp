#include "mocap_input.hpp"

#include "lfc/common/clock.hpp"
#include "lfc/rt/alloc_guard.hpp"

#include <pthread.h>
#include <sched.h>

namespace lfc::lfcd {

MocapInputThread::MocapInputThread(const rt::ThreadConfig& config, dds::MocapReader& reader,
                                   rt::LatestValue<MocapState>& out)
    : config_(config), reader_(reader), out_(out), monitor_(config.monitor_config()) {}

MocapInputThread::~MocapInputThread() { stop(); }

void MocapInputThread::start() {
  rt::lock_process_memory();
  thread_ = std::thread([this] { loop(); });
}

void MocapInputThread::stop() noexcept {
  stop_.store(true);
  reader_.wake();
  if (thread_.joinable()) thread_.join();
}

void MocapInputThread::loop() noexcept {
  ::pthread_setname_np(::pthread_self(), config_.name.c_str());
  if (config_.priority > 0) {
    const sched_param sp{config_.priority};
    got_fifo_.store(::pthread_setschedparam(::pthread_self(), SCHED_FIFO, &sp) == 0);
  }
  if (!config_.cpus.empty()) {
    cpu_set_t set;
    CPU_ZERO(&set);
    for (const int c : config_.cpus) CPU_SET(static_cast<std::size_t>(c), &set);
    ::pthread_setaffinity_np(::pthread_self(), sizeof set, &set);
  }
  const rt::alloc_guard::RtSectionGuard rt_section;
  const std::int64_t timeout_ns = config_.effective_event_timeout_ns();
  dds::MocapSample s;
  MocapState m;
  while (!stop_.load(std::memory_order_acquire)) {
    const std::int64_t wait_start = mono_now_ns();
    const auto r = reader_.wait_and_take(timeout_ns, s);
    if (stop_.load(std::memory_order_acquire)) break;
    const std::int64_t woke = mono_now_ns();
    rt::CycleSample cycle;
    cycle.woke_ns = woke;
    if (r.status == dds::MocapReader::Status::Sample) {
      cycle.planned_ns = s.receive_stamp_ns > 0 ? s.receive_stamp_ns : woke;
      m.pos_W_m = arr(s.pos_W_m);
      m.vel_W_mps = arr(s.vel_W_mps);
      m.q_WB = arrq(s.q_WB);
      m.vel_valid = s.vel_valid;
      m.receive_ns = s.receive_stamp_ns;
      m.sent_realtime_ns = s.capture_realtime_ns;
      m.valid_at_ns = s.valid_at_ns;
      m.seq = s.seq;
      m.rate_hz = reader_.processor().rate().stats(woke).rate_hz;
      const auto& c = reader_.processor().counters();
      m.rejected = c.received.load(std::memory_order_relaxed) - c.accepted.load(std::memory_order_relaxed);
      out_.write(m);  // signals the reference generator
      cycle.input_stamp_ns = s.capture_stamp_ns;
    } else {
      // Timeout, rejection or error: nothing new to hand over; the generator's own timeout and
      // the state machine's freshness checks take it from here.
      cycle.planned_ns = r.status == dds::MocapReader::Status::Timeout ? wait_start + timeout_ns : woke;
      cycle.event_timeout = true;
    }
    cycle.end_ns = mono_now_ns();
    monitor_.record(cycle);
  }
}

}  // namespace lfc::lfcd
