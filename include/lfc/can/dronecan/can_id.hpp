#pragma once
// DroneCAN (UAVCAN v0) 29-bit CAN identifiers and tail bytes. Pure, constexpr, RT-safe.
//
//   message   : prio[28:24] dtid[23:8]                          0 src[6:0] (1..127)
//   anonymous : prio[28:24] discriminator[23:10] dtid_low2[9:8] 0 0
//   service   : prio[28:24] service_id[23:16] request[15] dst[14:8] 1 src[6:0]
//
// Tail byte (last byte of every frame): start[7] end[6] toggle[5] transfer_id[4:0].

#include <cstdint>

namespace lfc::dronecan {

inline constexpr std::uint8_t kPriorityHighest = 0;
inline constexpr std::uint8_t kPriorityHigh = 8;
inline constexpr std::uint8_t kPriorityMedium = 16;
inline constexpr std::uint8_t kPriorityLow = 24;
inline constexpr std::uint8_t kPriorityLowest = 31;
inline constexpr std::uint8_t kMaxNodeId = 127;
inline constexpr std::uint8_t kTransferIdModulo = 32;

enum class FrameKind : std::uint8_t { message, anonymous, service };

struct CanId {
  FrameKind kind = FrameKind::message;
  std::uint8_t priority = 0;       ///< 0 (highest) .. 31 (lowest)
  std::uint16_t dtid = 0;          ///< message: 16-bit DTID; anonymous: low 2 bits only; service: 8-bit
  std::uint8_t src = 0;            ///< 1..127; 0 for anonymous frames
  std::uint8_t dst = 0;            ///< service frames only
  bool request = false;            ///< service frames only
  std::uint16_t discriminator = 0; ///< anonymous frames only (14 bit)
};

constexpr std::uint32_t message_can_id(std::uint8_t priority, std::uint16_t dtid, std::uint8_t src) noexcept {
  return (static_cast<std::uint32_t>(priority & 0x1FU) << 24) | (static_cast<std::uint32_t>(dtid) << 8) |
         (src & 0x7FU);
}

constexpr std::uint32_t anonymous_can_id(std::uint8_t priority, std::uint16_t discriminator,
                                         std::uint16_t dtid) noexcept {
  return (static_cast<std::uint32_t>(priority & 0x1FU) << 24) |
         (static_cast<std::uint32_t>(discriminator & 0x3FFFU) << 10) | (static_cast<std::uint32_t>(dtid & 0x3U) << 8);
}

constexpr std::uint32_t service_can_id(std::uint8_t priority, std::uint8_t service_id, bool request, std::uint8_t dst,
                                       std::uint8_t src) noexcept {
  return (static_cast<std::uint32_t>(priority & 0x1FU) << 24) | (static_cast<std::uint32_t>(service_id) << 16) |
         (request ? 1U << 15 : 0U) | (static_cast<std::uint32_t>(dst & 0x7FU) << 8) | 0x80U | (src & 0x7FU);
}

constexpr CanId decode_can_id(std::uint32_t id) noexcept {
  CanId c;
  c.priority = static_cast<std::uint8_t>((id >> 24) & 0x1FU);
  c.src = static_cast<std::uint8_t>(id & 0x7FU);
  if ((id & 0x80U) != 0) {
    c.kind = FrameKind::service;
    c.dtid = static_cast<std::uint16_t>((id >> 16) & 0xFFU);
    c.request = (id & (1U << 15)) != 0;
    c.dst = static_cast<std::uint8_t>((id >> 8) & 0x7FU);
  } else if (c.src == 0) {
    c.kind = FrameKind::anonymous;
    c.dtid = static_cast<std::uint16_t>((id >> 8) & 0x3U);
    c.discriminator = static_cast<std::uint16_t>((id >> 10) & 0x3FFFU);
  } else {
    c.kind = FrameKind::message;
    c.dtid = static_cast<std::uint16_t>((id >> 8) & 0xFFFFU);
  }
  return c;
}

struct Tail {
  bool start = false;
  bool end = false;
  bool toggle = false;
  std::uint8_t transfer_id = 0;  ///< 0..31
};

constexpr std::uint8_t make_tail(bool start, bool end, bool toggle, std::uint8_t transfer_id) noexcept {
  return static_cast<std::uint8_t>((start ? 0x80U : 0U) | (end ? 0x40U : 0U) | (toggle ? 0x20U : 0U) |
                                   (transfer_id & 0x1FU));
}

constexpr Tail parse_tail(std::uint8_t b) noexcept {
  return Tail{(b & 0x80U) != 0, (b & 0x40U) != 0, (b & 0x20U) != 0, static_cast<std::uint8_t>(b & 0x1FU)};
}

}  // namespace lfc::dronecan
