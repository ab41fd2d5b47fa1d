#include "lfc/dds/mocap_reader.hpp"

#include "lfc/common/clock.hpp"
#include "lfc/dds/conversions.hpp"

namespace lfc::dds {

MocapReader::MocapReader(Participant& p, const std::string& topic, const mocap::MocapConfig& cfg)
    : reader_(p, topic, QosClass::Stream), processor_(cfg), waiter_(reader_.get()) {
  // Room for long frame ids, so a reused sample's string does not grow while flying.
  sample_.header().frame_id().reserve(64);
}

MocapReader::~MocapReader() = default;

void MocapReader::wake() noexcept { waiter_.wake(); }

MocapReader::Result MocapReader::wait_and_take(std::int64_t timeout_ns, MocapState& out) noexcept {
  Result r;
  switch (waiter_.wait(timeout_ns)) {
    case SampleWaiter::Wake::Timeout: return r;
    case SampleWaiter::Wake::Error: r.status = Status::Error; return r;
    case SampleWaiter::Wake::Woken: r.status = Status::Woken; return r;
    case SampleWaiter::Wake::Data: break;
  }
  bool accepted = false;
  while (reader_.take(sample_, info_)) {
    ++r.taken;
    const std::int64_t mono = lfc::mono_now_ns();
    const std::int64_t real = lfc::realtime_now_ns();
    r.verdict = processor_.process(raw_pose_from_msg(sample_, mono, real), out);
    accepted = accepted || r.verdict == mocap::MocapVerdict::Accepted;
  }
  r.status = accepted ? Status::Sample : (r.taken > 0 ? Status::Rejected : Status::Timeout);
  return r;
}

}  // namespace lfc::dds
