#include "memory_listener.hpp"

#include <pthread.h>

namespace lfc::lfcd {

MemoryBusListener::MemoryBusListener(can::Transport& end, ReceiptQueue* receipts) : end_(end), receipts_(receipts) {}

MemoryBusListener::~MemoryBusListener() { stop(); }

void MemoryBusListener::start() {
  stop_.store(false);
  thread_ = std::thread([this] { loop(); });
}

void MemoryBusListener::stop() noexcept {
  stop_.store(true, std::memory_order_release);
  if (thread_.joinable()) thread_.join();
}

void MemoryBusListener::loop() noexcept {
  ::pthread_setname_np(::pthread_self(), "can_memory_end");
  can::Frame f;
  while (!stop_.load(std::memory_order_acquire)) {
    if (end_.receive(f, 50) != can::IoStatus::ok) continue;
    frames_.fetch_add(1, std::memory_order_relaxed);
    if (receipts_ != nullptr) {
      (void)receipts_->try_push(BusReceipt{f.stamp_ns, f.id, f.len > 0 ? f.data[f.len - 1] : std::uint8_t{0}});
    }
  }
}

}  // namespace lfc::lfcd
