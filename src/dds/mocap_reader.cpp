#include "lfc/dds/mocap_reader.hpp"

#include "lfc/common/clock.hpp"
#include "lfc/dds/conversions.hpp"

namespace lfc::dds {

MocapReader::MocapReader(Participant& p, const std::string& topic, const mocap::MocapConfig& cfg)
    : reader_(p, topic, QosClass::Stream), processor_(cfg) {
  fdds::StatusCondition& cond = reader_.get()->get_statuscondition();
  cond.set_enabled_statuses(fdds::StatusMask::data_available());
  waitset_.attach_condition(cond);
  waitset_.attach_condition(wake_);
  active_.reserve(4);
  // Room for long frame ids, so a reused sample's string does not grow while flying.
  sample_.header().frame_id().reserve(64);
}

MocapReader::~MocapReader() {
  waitset_.detach_condition(wake_);
  waitset_.detach_condition(reader_.get()->get_statuscondition());
}

void MocapReader::wake() noexcept { wake_.set_trigger_value(true); }

MocapReader::Result MocapReader::wait_and_take(std::int64_t timeout_ns, MocapState& out) noexcept {
  Result r;
  active_.clear();
  const eprosima::fastrtps::Duration_t timeout(static_cast<std::int32_t>(timeout_ns / 1'000'000'000LL),
                                 static_cast<std::uint32_t>(timeout_ns % 1'000'000'000LL));
  const auto rc = waitset_.wait(active_, timeout);
  if (rc == eprosima::fastrtps::types::ReturnCode_t::RETCODE_TIMEOUT) return r;
  if (rc != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
    r.status = Status::Error;
    return r;
  }
  if (wake_.get_trigger_value()) {
    wake_.set_trigger_value(false);
    r.status = Status::Woken;
    return r;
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
