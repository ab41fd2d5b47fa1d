#pragma once
// DroneCAN messages lfc speaks: value types with DSDL field names, their data type IDs and
// signatures, and encode/decode to/from serialized payloads. Pure, RT-safe, no heap.
//
//   uavcan.protocol.NodeStatus        341   sent at 1 Hz; received from every node (tracker)
//   uavcan.equipment.esc.RawCommand   1030  sent (output mode "motors")
//   uavcan.equipment.esc.Status       1034  received: per-ESC telemetry
//   uavcan.equipment.ahrs.Solution    1000  received: attitude and rates from the FC's IMU
//   lfc.AttitudeSetpoint              20000 sent (output mode "attitude"), vendor type,
//                                           idl/dsdl/lfc/20000.AttitudeSetpoint.uavcan
//
// encode(msg, out) writes the payload into `out` and returns its length in bytes, or 0 when
// `out` is too small (a RawCommand with no ESC encodes to 0 bytes too: check cmd_count).
// Values outside a field's range saturate (DSDL "saturated" cast mode), arrays longer than
// their capacity are cut to it. decode(payload, msg) returns false (msg unspecified) when the
// payload is too short, has an array length beyond capacity, or leaves stray bytes.
//
// Frames: ahrs.Solution and lfc.AttitudeSetpoint use NED world / FRD body (flight controller
// convention); frames.hpp converts to lfc's ENU / FLU.

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <type_traits>

#include "lfc/can/dronecan/transfer.hpp"

namespace lfc::dronecan {

struct NodeStatus {
  static constexpr const char* kName = "uavcan.protocol.NodeStatus";
  static constexpr std::uint16_t kDtid = 341;
  static constexpr std::uint64_t kSignature = 0x0F0868D0C1A7C6F1ULL;
  static constexpr std::size_t kMaxBytes = 7;
  static constexpr std::uint8_t kHealthOk = 0, kHealthWarning = 1, kHealthError = 2, kHealthCritical = 3;
  static constexpr std::uint8_t kModeOperational = 0, kModeInitialization = 1, kModeMaintenance = 2,
                                kModeSoftwareUpdate = 3, kModeOffline = 7;

  std::uint32_t uptime_sec = 0;
  std::uint8_t health = kHealthOk;       ///< 2 bits
  std::uint8_t mode = kModeOperational;  ///< 3 bits
  std::uint8_t sub_mode = 0;             ///< 3 bits
  std::uint16_t vendor_specific_status_code = 0;
};

struct RawCommand {
  static constexpr const char* kName = "uavcan.equipment.esc.RawCommand";
  static constexpr std::uint16_t kDtid = 1030;
  static constexpr std::uint64_t kSignature = 0x217F5C87D7EC951DULL;
  static constexpr std::size_t kCapacity = 20;
  static constexpr std::size_t kMaxBytes = 35;  // 20 x 14 bits, tail-array optimized
  static constexpr std::int16_t kMin = -8192, kMax = 8191;

  std::array<std::int16_t, kCapacity> cmd{};  ///< int14; negative is reverse, 0 is stop, 8191 full
  std::uint8_t cmd_count = 0;
};

struct EscStatus {
  static constexpr const char* kName = "uavcan.equipment.esc.Status";
  static constexpr std::uint16_t kDtid = 1034;
  static constexpr std::uint64_t kSignature = 0xA9AF28AEA2FBB254ULL;
  static constexpr std::size_t kMaxBytes = 14;

  std::uint32_t error_count = 0;
  float voltage = 0.0F;        ///< V
  float current = 0.0F;        ///< A
  float temperature = 0.0F;    ///< K
  std::int32_t rpm = 0;        ///< int18
  std::uint8_t power_rating_pct = 0;  ///< uint7, 0..127
  std::uint8_t esc_index = 0;         ///< uint5, 0..31
};

/// A DSDL dynamic array of float16 with capacity N.
template <std::size_t N>
struct Float16Array {
  std::array<float, N> v{};
  std::uint8_t count = 0;
};

struct AhrsSolution {
  static constexpr const char* kName = "uavcan.equipment.ahrs.Solution";
  static constexpr std::uint16_t kDtid = 1000;
  static constexpr std::uint64_t kSignature = 0x72A63A3C6F41FA9BULL;
  static constexpr std::size_t kMaxBytes = 84;  // 668 bits

  std::uint64_t timestamp_usec = 0;  ///< uavcan.Timestamp (uint56 usec, 0 = unknown)
  std::array<float, 4> orientation_xyzw{0.0F, 0.0F, 0.0F, 1.0F};  ///< q_NED_FRD, x y z w
  Float16Array<9> orientation_covariance;
  std::array<float, 3> angular_velocity{};     ///< rad/s, body FRD
  Float16Array<9> angular_velocity_covariance;
  std::array<float, 3> linear_acceleration{};  ///< m/s^2, body FRD
  Float16Array<9> linear_acceleration_covariance;
};

struct AttitudeSetpoint {
  static constexpr const char* kName = "lfc.AttitudeSetpoint";
  static constexpr std::uint16_t kDtid = 20000;
  /// Data type signature of idl/dsdl/lfc/20000.AttitudeSetpoint.uavcan (checked by a test).
  static constexpr std::uint64_t kSignature = 0x85443CE79C447E07ULL;
  static constexpr std::size_t kMaxBytes = 9;
  static constexpr std::uint8_t kYawModeAngle = 0, kYawModeRate = 1;

  bool armed = false;          ///< false: stop the motors (disarmed or killed)
  std::uint8_t yaw_mode = kYawModeAngle;
  float roll = 0.0F;           ///< rad, NED/FRD Z-Y-X Euler
  float pitch = 0.0F;          ///< rad
  float yaw = 0.0F;            ///< rad (angle mode) or rad/s (rate mode)
  float thrust = 0.0F;         ///< collective thrust, 0..1 of maximum
};

std::size_t encode(const NodeStatus& m, std::span<std::uint8_t> out) noexcept;
std::size_t encode(const RawCommand& m, std::span<std::uint8_t> out) noexcept;
std::size_t encode(const EscStatus& m, std::span<std::uint8_t> out) noexcept;
std::size_t encode(const AhrsSolution& m, std::span<std::uint8_t> out) noexcept;
std::size_t encode(const AttitudeSetpoint& m, std::span<std::uint8_t> out) noexcept;

bool decode(std::span<const std::uint8_t> payload, NodeStatus& m) noexcept;
bool decode(std::span<const std::uint8_t> payload, RawCommand& m) noexcept;
bool decode(std::span<const std::uint8_t> payload, EscStatus& m) noexcept;
bool decode(std::span<const std::uint8_t> payload, AhrsSolution& m) noexcept;
bool decode(std::span<const std::uint8_t> payload, AttitudeSetpoint& m) noexcept;

/// The types above, for the Reassembler (receive side) and the lfc-can tool.
inline constexpr std::array<TypeInfo, 5> kKnownTypes{{
    {NodeStatus::kName, NodeStatus::kDtid, NodeStatus::kSignature, NodeStatus::kMaxBytes},
    {RawCommand::kName, RawCommand::kDtid, RawCommand::kSignature, RawCommand::kMaxBytes},
    {EscStatus::kName, EscStatus::kDtid, EscStatus::kSignature, EscStatus::kMaxBytes},
    {AhrsSolution::kName, AhrsSolution::kDtid, AhrsSolution::kSignature, AhrsSolution::kMaxBytes},
    {AttitudeSetpoint::kName, AttitudeSetpoint::kDtid, AttitudeSetpoint::kSignature, AttitudeSetpoint::kMaxBytes},
}};

/// Encodes `m` and cuts it into the frames of one message transfer (see
/// encode_message_transfer). Returns the frame count, 0 on failure. RT-safe.
template <typename Msg>
std::size_t encode_frames(const Msg& m, std::uint8_t priority, std::uint8_t src, std::uint8_t transfer_id,
                          std::span<can::Frame> out) noexcept {
  std::array<std::uint8_t, Msg::kMaxBytes> buf{};
  const std::size_t n = encode(m, buf);
  if constexpr (std::is_same_v<Msg, RawCommand>) {
    if (n == 0 && m.cmd_count != 0) return 0;
  } else {
    if (n == 0) return 0;
  }
  return encode_message_transfer(priority, Msg::kDtid, src, transfer_id, Msg::kSignature,
                                 std::span<const std::uint8_t>(buf.data(), n), out);
}

}  // namespace lfc::dronecan
