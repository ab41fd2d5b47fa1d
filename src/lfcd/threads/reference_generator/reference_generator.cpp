#include "reference_generator.hpp"

#include "lfc/common/clock.hpp"

namespace lfc::lfcd {

ReferenceGenerator::ReferenceGenerator(const DaemonConfig& config, Buffers buffers)
    : buf_(buffers), stage_(config) {}

void ReferenceGenerator::cycle(rt::CycleContext& ctx) noexcept {
  ReferenceInputs in;
  if (buf_.mocap.read(mocap_) > 0) in.mocap = &mocap_;
  (void)buf_.bus.read(in.bus);
  if (buf_.supervisor.read(supervisor_) > 0) in.supervisor = &supervisor_;
  // The obstacle set (up to 32 obstacles, 3 KiB) is copied only when a new one was written.
  if (buf_.obstacles.version() != obstacles_version_) {
    const std::uint64_t v = buf_.obstacles.read(obstacles_);
    if (v > 0) obstacles_version_ = v;
  }
  if (obstacles_version_ > 0) in.obstacles = &obstacles_;
  if (buf_.fleet != nullptr && buf_.fleet->version() != fleet_version_) {  // 1.2 KiB: copied when new
    const std::uint64_t v = buf_.fleet->read(fleet_);
    if (v > 0) fleet_version_ = v;
  }
  if (fleet_version_ > 0) in.fleet = &fleet_;
  std::size_t n = 0;
  while (n < commands_.size()) {
    const command::CommandRequest* req = buf_.commands.front();
    if (req == nullptr) break;
    commands_[n++] = *req;
    buf_.commands.pop();
  }
  in.commands = std::span<const command::CommandRequest>(commands_.data(), n);

  ReferenceOutputs out = stage_.step(in, ctx.woke_ns);
  for (const CommandAnswer& a : out.answers) buf_.answers.try_push(a);  // a full queue drops (and counts) an ack
  for (const flight::Transition& t : out.transitions) buf_.transitions.try_push(t);
  if (out.metrics != nullptr) buf_.metrics.write(*out.metrics);
  out.reference.generated_ns = mono_now_ns();
  buf_.out.write(out.reference);  // wakes the position loop
  if (in.mocap != nullptr) ctx.input_stamp_ns = mocap_.receive_ns;
}

}  // namespace lfc::lfcd
