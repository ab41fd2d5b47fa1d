#pragma once
// Per-stage stamps of lfcd's chain for the latency benchmark (telemetry.stage_stamps_file or
// lfcd --stage-stamps FILE; off by default). The RT side only pushes small records into
// bounded SPSC queues; the supervisor (non-RT) drains them into a text file at its 10 Hz tick:
//
//   StageQueue    can_interface  -> supervisor: one StageStamps per mocap sample that drove a
//                                   command (shared_state.hpp)
//   ReceiptQueue  memory listener -> supervisor: one BusReceipt per frame the in-memory bus
//                                   delivered to its far end (can.backend memory only)
//
// File format (lfc-bench's stage B parses it, src/bench/stages.hpp), one record per line, ns:
//   # comment lines
//   m SENT_REALTIME DDS_RECEIVE REFERENCE POSITION CAN_WRITE REALTIME_MINUS_MONOTONIC
//   r RECEIVE_REALTIME CAN_ID TAIL_BYTE
//   dropped STAGE_RECORDS RECEIPTS        (last line, written by finish())
// `m` stages are CLOCK_MONOTONIC; REALTIME_MINUS_MONOTONIC (read when the line was written)
// puts them on the sender's CLOCK_REALTIME. A full queue drops the newest record and counts it.
//
// Threading: push on the queues from their one producer; StageStampWriter from one non-RT
// thread. RT-safety: the queues are (rt::SpscQueue); StageStampWriter is not (stdio).

#include "lfc/lfcd/shared_state.hpp"
#include "lfc/rt/spsc_queue.hpp"

#include <cstdint>
#include <cstdio>
#include <string>

namespace lfc::lfcd {

/// One frame taken off the bus by the in-memory bus's listener.
struct BusReceipt {
  std::int64_t receive_realtime_ns = 0;  ///< the bus's receive stamp (Frame::stamp_ns, CLOCK_REALTIME)
  std::uint32_t can_id = 0;
  std::uint8_t tail = 0;                 ///< last data byte (DroneCAN tail byte), 0 when empty
};

using StageQueue = rt::SpscQueue<StageStamps, 512>;
using ReceiptQueue = rt::SpscQueue<BusReceipt, 2048>;

class StageStampWriter {
 public:
  /// Creates (truncates) `path` and writes the header. Throws std::runtime_error naming the
  /// file and the reason when it cannot be opened. Not RT-safe.
  explicit StageStampWriter(const std::string& path);
  ~StageStampWriter();
  StageStampWriter(const StageStampWriter&) = delete;
  StageStampWriter& operator=(const StageStampWriter&) = delete;
  StageStampWriter(StageStampWriter&&) = delete;
  StageStampWriter& operator=(StageStampWriter&&) = delete;

  /// Writes every queued record (`receipts` may be null) and flushes. Returns the records
  /// written. The consumer side of both queues. Not RT-safe.
  std::size_t drain(StageQueue& stages, ReceiptQueue* receipts);
  /// Drains once more, writes the `dropped` line and closes the file. Not RT-safe.
  void finish(StageQueue& stages, ReceiptQueue* receipts);
  [[nodiscard]] const std::string& path() const noexcept { return path_; }

 private:
  std::string path_;
  std::FILE* file_ = nullptr;
};

}  // namespace lfc::lfcd
