#include "lfc/dds/sample_waiter.hpp"

#include <fastdds/dds/core/status/StatusMask.hpp>

namespace lfc::dds {

namespace fdds = eprosima::fastdds::dds;
using RC = eprosima::fastrtps::types::ReturnCode_t;

SampleWaiter::SampleWaiter(fdds::DataReader* reader) : reader_(reader) {
  fdds::StatusCondition& cond = reader_->get_statuscondition();
  cond.set_enabled_statuses(fdds::StatusMask::data_available());
  waitset_.attach_condition(cond);
  waitset_.attach_condition(wake_);
  active_.reserve(4);
}

SampleWaiter::~SampleWaiter() {
  waitset_.detach_condition(wake_);
  waitset_.detach_condition(reader_->get_statuscondition());
}

SampleWaiter::Wake SampleWaiter::wait(std::int64_t timeout_ns) noexcept {
  constexpr std::int64_t kNsPerS = 1'000'000'000;
  active_.clear();
  const eprosima::fastrtps::Duration_t timeout(static_cast<std::int32_t>(timeout_ns / kNsPerS),
                                               static_cast<std::uint32_t>(timeout_ns % kNsPerS));
  const RC rc = waitset_.wait(active_, timeout);
  if (rc == RC::RETCODE_TIMEOUT) return Wake::Timeout;
  if (rc != RC::RETCODE_OK) return Wake::Error;
  if (wake_.get_trigger_value()) {
    wake_.set_trigger_value(false);
    return Wake::Woken;
  }
  return Wake::Data;
}

void SampleWaiter::wake() noexcept { wake_.set_trigger_value(true); }

void SampleWaiter::clear_wake() noexcept { wake_.set_trigger_value(false); }

}  // namespace lfc::dds
