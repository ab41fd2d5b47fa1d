#include "mocap_input.hpp"

#include "lfc/common/clock.hpp"

namespace lfc::lfcd {

MocapInputThread::MocapInputThread(const rt::ThreadConfig& config, dds::MocapReader& reader,
                                   rt::LatestValue<MocapState>& out)
    : reader_(reader),
      out_(out),
      thread_(config, rt::WaitingBody{[this](rt::CycleContext& ctx, std::int64_t timeout) { cycle(ctx, timeout); },
                                      [this] { reader_.wake(); }}) {}

void MocapInputThread::cycle(rt::CycleContext& ctx, std::int64_t timeout_ns) noexcept {
  const std::int64_t wait_start = mono_now_ns();
  const auto r = reader_.wait_and_take(timeout_ns, sample_);
  const std::int64_t woke = mono_now_ns();
  ctx.woke_ns = woke;
  if (r.status != dds::MocapReader::Status::Sample) {
    // Timeout, rejection or error: nothing new to hand over; the generator's own timeout and
    // the state machine's freshness checks take it from here.
    ctx.planned_ns = r.status == dds::MocapReader::Status::Timeout ? wait_start + timeout_ns : woke;
    ctx.event_timeout = true;
    return;
  }
  ctx.planned_ns = sample_.receive_ns > 0 ? sample_.receive_ns : woke;
  out_.write(sample_);  // as the processor made it; signals the reference generator
  ctx.input_stamp_ns = sample_.capture_stamp_ns;
}

}  // namespace lfc::lfcd
