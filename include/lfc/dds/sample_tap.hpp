#pragma once
// lfc::dds::SampleTap: sees every sample this process's writers published and its readers
// took, for lfcd's onboard flight logger (src/lfcd/logger/). A Participant carrying a tap
// (Participant::set_tap, before any reader or writer is made) offers it each new endpoint once,
// at start-up (attach: not RT-safe); the endpoints it accepted then call on_sample after every
// successful write and every valid take, on the thread that wrote or took, which may be an RT
// thread (the mocap input takes its poses): on_sample must be RT-safe, noexcept, never block.

#include <cstdint>
#include <string>

namespace lfc::dds {

class SampleTap {
 public:
  SampleTap() = default;
  virtual ~SampleTap() = default;
  SampleTap(const SampleTap&) = delete;
  SampleTap& operator=(const SampleTap&) = delete;
  SampleTap(SampleTap&&) = delete;
  SampleTap& operator=(SampleTap&&) = delete;

  /// The QoS an endpoint was created with (what a writer offers; what a reader requests).
  struct EndpointQos {
    bool reliable = false;
    bool transient_local = false;
    std::uint32_t keep_last_depth = 0;  ///< 0: KEEP_ALL
  };
  /// A reader or writer of `topic` with the DDS type `type_name` was created: the stream id its
  /// samples carry, or -1 to leave it untapped. Not RT-safe; called from the endpoint's
  /// constructor.
  virtual int attach(const std::string& topic, const std::string& type_name, bool writer, const EndpointQos& qos) = 0;
  /// One sample of stream `id` (the endpoint's type). RT-safe by contract.
  virtual void on_sample(int id, const void* sample) noexcept = 0;
};

}  // namespace lfc::dds
