#pragma once
// The far end of lfcd's in-memory CAN bus (can.backend memory, benchmark mode only): a thread
// that takes every frame lfcd's CAN interface puts on the bus and, when stage stamps are on,
// records the bus's receive stamp of each (BusReceipt: Frame::stamp_ns, CLOCK_REALTIME, taken
// when the frame entered this end's queue, as the kernel's SO_TIMESTAMP is on vcan) for
// lfc-bench's CAN-receive stamp: the role the benchmark's raw socket plays on SocketCAN. The
// stamp is the bus's, not this thread's take time, so this thread's own scheduling is not
// counted (it is not counted on SocketCAN either). It answers nothing: lfcd runs disarmed in
// the benchmark (no flight controller or ESC is simulated, docs/benchmarks.md).
//
// Like that socket's reader in lfc-bench, it is an ordinary (SCHED_OTHER) thread.
// Threading: start()/stop() from the composition root; the loop owns the endpoint.
// RT-safety: the loop allocates nothing (a receive with a 50 ms timeout, one queue push).

#include "lfc/can/transport.hpp"
#include "stage_stamps.hpp"

#include <atomic>
#include <cstdint>
#include <thread>

namespace lfc::lfcd {

class MemoryBusListener {
 public:
  /// `end` (the bus's other endpoint) and `receipts` (null: record nothing) outlive this.
  MemoryBusListener(can::Transport& end, ReceiptQueue* receipts);
  ~MemoryBusListener();
  MemoryBusListener(const MemoryBusListener&) = delete;
  MemoryBusListener& operator=(const MemoryBusListener&) = delete;
  MemoryBusListener(MemoryBusListener&&) = delete;
  MemoryBusListener& operator=(MemoryBusListener&&) = delete;

  void start();
  /// Ends the loop (within its 50 ms receive timeout) and joins. Idempotent.
  void stop() noexcept;
  [[nodiscard]] std::uint64_t frames() const noexcept { return frames_.load(std::memory_order_relaxed); }

 private:
  void loop() noexcept;
  can::Transport& end_;
  ReceiptQueue* receipts_;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> frames_{0};
  std::thread thread_;
};

}  // namespace lfc::lfcd
