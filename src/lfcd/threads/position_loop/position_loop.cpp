#include "position_loop.hpp"

#include "lfc/common/clock.hpp"

namespace lfc::lfcd {

PositionLoop::PositionLoop(const DaemonConfig& config, rt::LatestValue<ReferenceState>& in,
                           rt::LatestValue<AttitudeCommand>& out)
    : in_(in), out_(out), stage_(config) {}

void PositionLoop::cycle(rt::CycleContext& ctx) noexcept {
  ReferenceState r;
  if (in_.read(r) == 0) return;
  AttitudeCommand c = stage_.step(r, ctx.woke_ns);
  c.position_done_ns = mono_now_ns();
  out_.write(c);  // wakes the CAN interface
  ctx.input_stamp_ns = r.mocap.receive_ns > 0 ? r.mocap.receive_ns : rt::kNoInput;
}

}  // namespace lfc::lfcd
