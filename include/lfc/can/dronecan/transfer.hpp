#pragma once
// DroneCAN (UAVCAN v0) transport: transfers <-> CAN frames. Pure (no I/O), RT-safe, no heap.
//
// Sending: encode_message_transfer() cuts a serialized payload into frames (single frame when
// it fits in 7 bytes, else CRC + payload over as many frames as needed, toggle from 0) into a
// caller's fixed array. TransferIdCounters hands out the per-(type, destination) transfer IDs.
//
// Receiving: Reassembler keeps a fixed table of slots, one per (source node, data type) in
// progress, each with a fixed kMaxPayloadBytes buffer. A frame is checked (extended ID,
// message kind, known type, tail byte, toggle, transfer ID, length, CRC, size) and either
// consumed, completes a transfer, or is dropped with a reason that is counted. The 2 s
// transfer-ID timeout resets a slot that has been silent for longer. Nothing throws; no
// input can make it read or write outside its buffers.
//
// Threading: one instance per thread (no internal locking).

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "lfc/can/dronecan/can_id.hpp"
#include "lfc/can/frame.hpp"

namespace lfc::dronecan {

/// Largest payload lfc sends or reassembles (ahrs.Solution is at most 84 bytes).
inline constexpr std::size_t kMaxPayloadBytes = 128;
/// Frames of the largest transfer: (payload + 2 CRC bytes) in 7-byte pieces.
inline constexpr std::size_t kMaxTransferFrames = (kMaxPayloadBytes + 2 + 6) / 7;
inline constexpr std::int64_t kTransferIdTimeout_ns = 2'000'000'000;

/// What the receiver needs to know about a data type.
struct TypeInfo {
  const char* name;               ///< full DSDL name, e.g. "uavcan.protocol.NodeStatus"
  std::uint16_t dtid;
  std::uint64_t signature;        ///< data type signature (seeds the transfer CRC)
  std::size_t max_payload_bytes;  ///< longer transfers are dropped as oversize
};

/// Cuts `payload` into the frames of one message transfer. Returns the number of frames
/// written to `out` (stamp_ns 0), or 0 when the payload is larger than kMaxPayloadBytes, `out`
/// is too small, src is not 1..127 or priority is not 0..31. RT-safe.
std::size_t encode_message_transfer(std::uint8_t priority, std::uint16_t dtid, std::uint8_t src,
                                    std::uint8_t transfer_id, std::uint64_t signature,
                                    std::span<const std::uint8_t> payload, std::span<can::Frame> out) noexcept;

/// Transfer-ID counters per (data type, destination node; 0 for broadcasts), wrapping at 32.
/// Fixed capacity: a 17th distinct key reuses the last slot (lfc sends fewer types). RT-safe.
class TransferIdCounters {
 public:
  /// Returns the transfer ID to use now and advances the counter.
  std::uint8_t next(std::uint16_t dtid, std::uint8_t dst = 0) noexcept;

 private:
  struct Entry {
    bool used = false;
    std::uint16_t dtid = 0;
    std::uint8_t dst = 0;
    std::uint8_t tid = 0;
  };
  std::array<Entry, 16> entries_{};
};

/// Why a frame did not (yet) produce a transfer. `consumed` and `complete` are not errors.
enum class RxStatus : std::uint8_t {
  consumed,          ///< part of a multi-frame transfer in progress
  complete,          ///< a transfer completed: see Reassembler::transfer()
  not_extended,      ///< 11-bit frame: not DroneCAN
  empty_frame,       ///< no tail byte
  service_frame,     ///< service request/response: lfc does not serve or call services
  unknown_type,      ///< data type ID not in the table given to the Reassembler
  missing_start,     ///< continuation frame without a transfer in progress
  wrong_toggle,      ///< toggle bit out of sequence (lost, duplicated or reordered frame)
  wrong_transfer_id, ///< continuation frame of another transfer
  duplicate,         ///< repeat of the transfer just completed (same transfer ID within 2 s)
  bad_length,        ///< a start or middle frame of a multi-frame transfer that is not 8 bytes
  crc_mismatch,      ///< multi-frame transfer whose CRC does not match
  oversize,          ///< longer than the type's maximum or than kMaxPayloadBytes
  anonymous_multi,   ///< anonymous transfers must be single-frame
  no_slot,           ///< every slot is busy with a transfer in progress
  count_             ///< number of values (array size)
};

const char* to_string(RxStatus s) noexcept;

struct RxStats {
  std::array<std::uint32_t, static_cast<std::size_t>(RxStatus::count_)> by_status{};
  std::uint32_t incomplete = 0;  ///< transfers abandoned (a new start or timeout before the end)
  [[nodiscard]] std::uint32_t of(RxStatus s) const noexcept { return by_status[static_cast<std::size_t>(s)]; }
  /// Frames dropped for any reason but not_extended / service_frame / unknown_type (foreign traffic).
  [[nodiscard]] std::uint32_t malformed() const noexcept;
};

/// A completed transfer; `payload` points into the Reassembler and stays valid until the next
/// accept() call.
struct RxTransfer {
  const TypeInfo* type = nullptr;
  std::uint8_t priority = 0;
  std::uint8_t src = 0;             ///< 0 for anonymous transfers
  std::uint8_t transfer_id = 0;
  std::int64_t stamp_ns = 0;        ///< `now_ns` given with the first frame
  std::span<const std::uint8_t> payload;
};

class Reassembler {
 public:
  static constexpr std::size_t kSlots = 32;

  /// `types` must outlive the Reassembler (normally the static kKnownTypes table).
  explicit Reassembler(std::span<const TypeInfo> types) noexcept : types_(types) {}
  Reassembler(const Reassembler&) = delete;
  Reassembler& operator=(const Reassembler&) = delete;

  /// Feeds one received frame; `now_ns` is the receive time (any monotonic clock in ns).
  /// Counts the outcome in stats(). RT-safe (bounded work: a linear scan of kSlots).
  RxStatus accept(const can::Frame& frame, std::int64_t now_ns) noexcept;
  /// The transfer completed by the last accept() that returned RxStatus::complete.
  [[nodiscard]] const RxTransfer& transfer() const noexcept { return done_; }
  [[nodiscard]] const RxStats& stats() const noexcept { return stats_; }
  [[nodiscard]] const TypeInfo* find_type(std::uint16_t dtid) const noexcept;
  /// Transfers in progress (for tests and diagnostics).
  [[nodiscard]] std::size_t active_slots() const noexcept;

 private:
  struct Slot {
    bool used = false;
    bool active = false;          ///< a multi-frame transfer is in progress
    bool has_last = false;        ///< last_tid holds the last completed transfer's ID
    std::uint8_t src = 0;
    std::uint16_t dtid = 0;
    std::uint8_t tid = 0;         ///< transfer in progress
    std::uint8_t last_tid = 0;
    bool next_toggle = false;
    std::uint8_t priority = 0;
    std::uint16_t crc = 0;
    std::size_t size = 0;
    std::int64_t start_ns = 0;
    std::int64_t last_ns = 0;
    std::array<std::uint8_t, kMaxPayloadBytes> buf{};
  };
  RxStatus count(RxStatus s) noexcept;
  Slot* find_or_claim(std::uint8_t src, std::uint16_t dtid, bool claim, std::int64_t now_ns) noexcept;
  RxStatus finish(Slot& s, const TypeInfo& type, std::span<const std::uint8_t> payload) noexcept;

  std::span<const TypeInfo> types_;
  std::array<Slot, kSlots> slots_{};
  RxStats stats_{};
  RxTransfer done_{};
};

}  // namespace lfc::dronecan
