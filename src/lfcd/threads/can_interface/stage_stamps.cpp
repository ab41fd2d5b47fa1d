#include "stage_stamps.hpp"

#include "lfc/common/clock.hpp"

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace lfc::lfcd {

StageStampWriter::StageStampWriter(const std::string& path) : path_(path) {
  file_ = std::fopen(path.c_str(), "w");
  if (file_ == nullptr) {
    throw std::runtime_error("stage_stamps_file '" + path + "': cannot create: " + std::strerror(errno));
  }
  std::fputs("# lfcd stage stamps v1 (ns; m stages on CLOCK_MONOTONIC)\n"
             "# m SENT_REALTIME DDS_RECEIVE REFERENCE POSITION CAN_WRITE REALTIME_MINUS_MONOTONIC\n"
             "# r RECEIVE_REALTIME CAN_ID TAIL_BYTE\n",
             file_);
  std::fflush(file_);
}

StageStampWriter::~StageStampWriter() {
  if (file_ != nullptr) std::fclose(file_);
}

std::size_t StageStampWriter::drain(StageQueue& stages, ReceiptQueue* receipts) {
  if (file_ == nullptr) return 0;
  std::size_t n = 0;
  const long long offset = static_cast<long long>(lfc::realtime_now_ns() - lfc::mono_now_ns());
  StageStamps s;
  while (stages.try_pop(s)) {
    std::fprintf(file_, "m %lld %lld %lld %lld %lld %lld\n", static_cast<long long>(s.sent_realtime_ns),
                 static_cast<long long>(s.dds_receive_ns), static_cast<long long>(s.reference_ns),
                 static_cast<long long>(s.position_ns), static_cast<long long>(s.can_write_ns), offset);
    ++n;
  }
  BusReceipt r;
  while (receipts != nullptr && receipts->try_pop(r)) {
    std::fprintf(file_, "r %lld %u %u\n", static_cast<long long>(r.receive_realtime_ns), r.can_id,
                 static_cast<unsigned>(r.tail));
    ++n;
  }
  std::fflush(file_);
  return n;
}

void StageStampWriter::finish(StageQueue& stages, ReceiptQueue* receipts) {
  if (file_ == nullptr) return;
  (void)drain(stages, receipts);
  std::fprintf(file_, "dropped %llu %llu\n", static_cast<unsigned long long>(stages.dropped()),
               static_cast<unsigned long long>(receipts != nullptr ? receipts->dropped() : 0));
  std::fclose(file_);
  file_ = nullptr;
}

}  // namespace lfc::lfcd
