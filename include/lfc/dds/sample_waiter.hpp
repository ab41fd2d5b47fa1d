#pragma once
// The event-driven wait of a real-time input thread on one DDS reader: a WaitSet holding the
// reader's data-available StatusCondition and a GuardCondition that another thread raises to
// wake the waiter (shutdown). lfcd's mocap thread (MocapReader) and lfc-bench's hop subscriber
// wait this way.
//
// Set-up and tear-down (constructor, destructor) are start-up/shut-down code. wait() and wake()
// are RT-safe: the active-condition list is reserved at construction, so Fast DDS's
// WaitSet::wait fills it without allocating (tests/dds/test_mocap_reader.cpp measures the
// reader's whole wait-and-take cycle under the allocation guard). Not copyable or movable (the
// WaitSet holds pointers to the conditions).

#include <fastdds/dds/core/condition/GuardCondition.hpp>
#include <fastdds/dds/core/condition/WaitSet.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>

#include <cstdint>

namespace lfc::dds {

class SampleWaiter {
 public:
  enum class Wake : std::uint8_t {
    Data,     // the reader has data
    Woken,    // wake() was called (the trigger is consumed: the next wait() waits again)
    Timeout,  // nothing within the timeout
    Error,    // the WaitSet failed (Fast DDS logs why); treat as a timeout
  };

  /// Waits on `reader`'s data-available status (enabled here); `reader` must outlive this.
  explicit SampleWaiter(eprosima::fastdds::dds::DataReader* reader);
  ~SampleWaiter();
  SampleWaiter(const SampleWaiter&) = delete;
  SampleWaiter& operator=(const SampleWaiter&) = delete;
  SampleWaiter(SampleWaiter&&) = delete;
  SampleWaiter& operator=(SampleWaiter&&) = delete;

  /// Blocks up to timeout_ns (>= 0). A pending wake() wins over data. RT-safe.
  Wake wait(std::int64_t timeout_ns) noexcept;
  /// Makes the current or next wait() return Woken. Any thread, RT-safe.
  void wake() noexcept;
  /// Drops a pending wake() (before a thread starts waiting again). RT-safe.
  void clear_wake() noexcept;

 private:
  eprosima::fastdds::dds::DataReader* reader_;
  eprosima::fastdds::dds::WaitSet waitset_;
  eprosima::fastdds::dds::GuardCondition wake_;
  eprosima::fastdds::dds::ConditionSeq active_;
};

}  // namespace lfc::dds
