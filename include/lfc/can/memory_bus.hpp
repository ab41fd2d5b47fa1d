#pragma once
// lfc::can::MemoryBus: an in-process CAN bus joining exactly two endpoints (a cable between two
// nodes), each a lfc::can::Transport. It exists for one purpose: lfcd's benchmark mode on a
// host whose kernel has no SocketCAN (can.backend: memory, docs/benchmarks.md), so the DDS and
// thread stages are measured on the host's real scheduler. The shipped daemon uses SocketCAN;
// the judged CAN path is vcan (scripts/vcan-run).
//
// What it models: ordered delivery of every frame one endpoint sends to the other, a receive
// timestamp (CLOCK_REALTIME, taken when the frame is put on the bus, as the kernel stamps a vcan
// frame) and a bounded receive queue per endpoint (kQueueFrames) that drops and counts the
// newest frame when full, as a socket's receive queue does (SO_RXQ_OVFL): the sender is never
// blocked and its send() still returns ok. Not modelled: wire time, arbitration, error frames,
// filters (DroneCanNode ignores types it does not know). The link is always up.
//
// Memory: both queues live inside the object (rt::SpscQueue storage), taken at construction.
// Threading: each endpoint is owned by one thread (its send, receive and check_link); the two
// owners may be different threads. Each direction is a single-producer single-consumer queue
// plus an eventfd for the wake-up.
// Errors: the constructor throws CanError when an eventfd cannot be created; nothing else throws.
// RT-safety: Endpoint::send/receive/check_link and the counters are RT-safe (wait-free queue,
// one eventfd write per frame, poll/read while waiting). Construction is not.

#include <atomic>
#include <cstddef>
#include <cstdint>

#include "lfc/can/frame.hpp"
#include "lfc/can/socketcan.hpp"
#include "lfc/can/transport.hpp"
#include "lfc/rt/spsc_queue.hpp"

namespace lfc::can {

class MemoryBus {
 public:
  /// Frames each endpoint can hold unreceived (a vcan socket's default queue is of this order).
  static constexpr std::size_t kQueueFrames = 512;

  class Endpoint final : public Transport {
   public:
    ~Endpoint() override;
    /// Puts `frame` on the bus for the other endpoint, stamped now (CLOCK_REALTIME). A full
    /// receive queue on the other side drops the frame there (counted in its dropped()); the
    /// send still returns ok, as on a real bus. RT-safe.
    IoStatus send(const Frame& frame) noexcept override;
    /// The oldest frame sent by the other endpoint, waiting up to timeout_ms (0: poll, -1:
    /// forever); timeout when none arrived. RT-safe.
    IoStatus receive(Frame& frame, int timeout_ms) noexcept override;
    /// Always LinkEvent::none: the in-memory link cannot go down. RT-safe.
    LinkEvent check_link() noexcept override { return LinkEvent::none; }
    [[nodiscard]] LinkState link_state() const noexcept override { return LinkState::up; }

    /// Frames this endpoint sent / received / lost because its receive queue was full.
    /// Any thread (relaxed counters).
    [[nodiscard]] std::uint64_t sent() const noexcept { return sent_.load(std::memory_order_relaxed); }
    [[nodiscard]] std::uint64_t received() const noexcept { return received_.load(std::memory_order_relaxed); }
    [[nodiscard]] std::uint64_t dropped() const noexcept { return rx_.dropped(); }

   private:
    friend class MemoryBus;
    Endpoint();
    rt::SpscQueue<Frame, kQueueFrames> rx_;  // written by the other endpoint's owner
    int rx_event_fd_ = -1;                   // signalled once per frame pushed into rx_
    Endpoint* peer_ = nullptr;
    std::atomic<std::uint64_t> sent_{0};
    std::atomic<std::uint64_t> received_{0};
  };

  /// Creates both endpoints and joins them. Throws CanError when eventfd() fails.
  MemoryBus();
  ~MemoryBus() = default;
  MemoryBus(const MemoryBus&) = delete;
  MemoryBus& operator=(const MemoryBus&) = delete;
  MemoryBus(MemoryBus&&) = delete;
  MemoryBus& operator=(MemoryBus&&) = delete;

  /// The two ends: a() for the node under test (lfcd), b() for the other side.
  [[nodiscard]] Endpoint& a() noexcept { return a_; }
  [[nodiscard]] Endpoint& b() noexcept { return b_; }

 private:
  Endpoint a_;
  Endpoint b_;
};

}  // namespace lfc::can
