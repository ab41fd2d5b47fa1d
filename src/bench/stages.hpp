#pragma once
// Stage B's arithmetic, without I/O beyond reading one file: pairing the mocap publisher's send
// stamps with the CAN receive stamps (the end-to-end figure), and the per-stage breakdown from
// lfcd's stage-stamp file (lfcd --stage-stamps FILE; format in
// src/lfcd/threads/can_interface/stage_stamps.hpp).
//
// The stages of one mocap sample i (e2e_stages in the JSON, in this order):
//   publish_to_dds_receive    lfcd took it from DDS - the publisher's send stamp (header stamp)
//   dds_receive_to_reference  reference generated - DDS receive
//   reference_to_position     position loop done - reference generated
//   position_to_can_write     the command transfer's last frame written - position loop done
//   can_write_to_can_receive  the receiving side's receive stamp of that frame - CAN write
// A record is tied to its sample exactly: its sent stamp is the sample's header stamp, i.e. the
// publisher's send stamp. Its CAN receive is the first command-transfer end received at or after
// the record's position-loop instant (the CAN thread sends the newest command next), when it
// comes before the next record's position-loop instant; otherwise the last stage is not counted
// for that record.
//
// Clocks: send and receive stamps are CLOCK_REALTIME; lfcd's stages are CLOCK_MONOTONIC and are
// moved onto CLOCK_REALTIME with the offset lfcd wrote next to each record.
// Not RT-safe (allocates); the orchestrator calls these after the run.

#include "us_histogram.hpp"

#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace lfc::bench {

/// The e2e_stages keys, in chain order.
inline constexpr std::array<const char*, 5> kStageNames = {
    "publish_to_dds_receive", "dds_receive_to_reference", "reference_to_position", "position_to_can_write",
    "can_write_to_can_receive"};

/// DroneCAN data type IDs of lfcd's commands (lfc.AttitudeSetpoint, uavcan.equipment.esc.RawCommand;
/// lfc/can/dronecan/messages.hpp, checked against it in e2e.cpp).
inline constexpr std::uint16_t kAttitudeSetpointDtid = 20000;
inline constexpr std::uint16_t kRawCommandDtid = 1030;

/// True for the last frame of a command transfer: a message frame (29-bit ID, service bit 7
/// clear) of one of the two command types whose tail byte has the end-of-transfer bit (0x40).
bool is_command_transfer_end(std::uint32_t can_id, std::uint8_t tail) noexcept;

/// One `m` line of lfcd's stage-stamp file.
struct StageRecord {
  std::int64_t sent_realtime_ns = 0;
  std::int64_t dds_receive_ns = 0;
  std::int64_t reference_ns = 0;
  std::int64_t position_ns = 0;
  std::int64_t can_write_ns = 0;
  std::int64_t realtime_minus_mono_ns = 0;
};

struct StageFile {
  std::vector<StageRecord> records;        // in file order (= chain order)
  std::vector<std::int64_t> receipts;      // `r` lines that end a command transfer, sorted
  std::uint64_t other_receipts = 0;        // `r` lines of other frames (NodeStatus, first frames)
  std::uint64_t dropped_records = 0;       // from the `dropped` line
  std::uint64_t dropped_receipts = 0;
  bool complete = false;                   // the `dropped` line was there (lfcd ended cleanly)
};

/// Reads lfcd's stage-stamp file. Throws std::runtime_error naming the file and line of a
/// malformed line, or the file when it cannot be opened.
StageFile read_stage_file(const std::string& path);

/// Pairs each send with the first receive in [send_i, send_{i+1}) (both sorted ascending) and
/// adds rx - send to `into`. Returns the number of sends without a receive.
std::uint64_t match_e2e(const std::vector<std::int64_t>& sends, const std::vector<std::int64_t>& receives,
                        UsHistogram& into);

/// The per-stage figures of `records` against the sorted CAN `receives` (CLOCK_REALTIME), one
/// entry per kStageNames in that order, each from a histogram with `limit_us`. `no_receive`
/// counts the records whose CAN receive was not found.
std::vector<std::pair<std::string, Percentiles>> stage_breakdown(const std::vector<StageRecord>& records,
                                                                 const std::vector<std::int64_t>& receives,
                                                                 std::int64_t limit_us, std::uint64_t& no_receive);

/// lfcd's own chain per record, DDS receive -> the command's last frame written (CLOCK_MONOTONIC
/// both): the time the four RT threads and their hand-overs take, measured as one interval
/// rather than as a sum of the stages' percentiles.
Percentiles chain_summary(const std::vector<StageRecord>& records, std::int64_t limit_us);

}  // namespace lfc::bench
