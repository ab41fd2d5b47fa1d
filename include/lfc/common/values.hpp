#pragma once
// The plain value forms that cross threads and processes: trivially copyable, no Eigen (Eigen
// types are not trivially copyable; the math converts at its own edge, e.g. lfcd's eig()/arr()).
//
//   Vec3  x, y, z, in the frame its name says (W ENU, B FLU inside lfc)
//   Quat  w, x, y, z: the one quaternion order inside lfc, Hamilton product, q_WB rotates B
//         vectors into W. Wire formats keep their own order at the codec (DroneCAN's
//         ahrs.Solution is x, y, z, w: lfc/can/dronecan/frames.hpp converts).

#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace lfc {

using Vec3 = std::array<double, 3>;
using Quat = std::array<double, 4>;  ///< w, x, y, z

inline constexpr Quat kIdentityQuat{1.0, 0.0, 0.0, 0.0};

/// A fixed-capacity, NUL-terminated text field (reasons, names) that keeps values trivially
/// copyable. Longer input is truncated. RT-safe.
template <std::size_t N>
struct FixedText {
  std::array<char, N> chars{};
  FixedText() = default;
  FixedText(std::string_view s) { assign(s); }  // NOLINT: implicit on purpose
  void assign(std::string_view s) noexcept {
    const std::size_t n = s.size() < N - 1 ? s.size() : N - 1;
    for (std::size_t i = 0; i < n; ++i) chars[i] = s[i];
    chars[n] = '\0';
  }
  [[nodiscard]] std::string_view view() const noexcept { return {chars.data()}; }
  [[nodiscard]] bool empty() const noexcept { return chars[0] == '\0'; }
};

/// Obstacles: one form from the DDS take (rt/lfc/obstacles, or a mocap body) to the guidance's
/// edge (lfc::guidance::ObstacleState::from), through lfcd's latest-value buffer.
inline constexpr std::size_t kMaxObstacles = 32;  ///< = the IDL sequence bound

enum class ObstacleShape : std::uint8_t { Cylinder = 0, Sphere = 1 };

struct Obstacle {
  std::uint32_t id = 0;
  Vec3 pos_W_m{};    ///< centre (a cylinder's axis point at its centre height)
  Vec3 vel_W_mps{};
  ObstacleShape shape = ObstacleShape::Cylinder;
  double radius_m = 0.0;
  double height_m = 0.0;            ///< cylinder: full height
  double detection_radius_m = 0.0;  ///< the avoidance zone's radius (>= radius_m)
  Vec3 zone_gain_mps{};             ///< a_x, a_y, a_z (paper eq. 15)
  Vec3 zone_extent_m{};             ///< c_x, c_y, c_z (paper eq. 15)
  std::int64_t stamp_ns = 0;        ///< CLOCK_MONOTONIC, mapped from the header stamp
};

struct ObstacleSet {
  std::array<Obstacle, kMaxObstacles> items{};
  std::size_t count = 0;
  std::int64_t stamp_ns = 0;
};

/// One accepted mocap sample of the vehicle's rigid body, in the one form it has from the mocap
/// processor (lfc::dds::MocapProcessor, fed by the DDS take) to the CAN write: the mocap thread
/// hands it over as it is, and ReferenceState carries it. seq == 0: nothing received yet.
/// Stamps: CLOCK_MONOTONIC ns unless named realtime.
struct MocapState {
  Vec3 pos_W_m{};             ///< latency-compensated to valid_at_ns when enabled
  Vec3 vel_W_mps{};           ///< Kalman filter estimate; meaningful when vel_valid
  Quat q_WB = kIdentityQuat;  ///< as measured (not predicted)
  Vec3 measured_pos_W_m{};    ///< the raw measurement, in W
  bool vel_valid = false;     ///< false until the filter has seen two samples
  std::int64_t capture_stamp_ns = 0;  ///< capture time mapped onto CLOCK_MONOTONIC
  std::int64_t sent_realtime_ns = 0;  ///< the header stamp as sent (sender's CLOCK_REALTIME)
  std::int64_t receive_ns = 0;        ///< taken from DDS
  std::int64_t valid_at_ns = 0;       ///< the instant pos_W_m refers to
  double age_s = 0.0;                 ///< receive minus capture (the latency compensated)
  std::uint64_t seq = 0;              ///< accepted-sample counter, from 1
  double rate_hz = 0.0;               ///< measured arrival rate at receive_ns
  std::uint64_t rejected = 0;         ///< samples refused so far (NaN, jump, stale, ...)
};

/// One ESC as lfc reports it, from its esc.Status: lfcd's BusHealth (CAN thread -> the others)
/// and rt/lfc/health carry this one form; the DDS edge converts age to seconds.
struct EscReport {
  std::uint8_t esc_index = 0;
  bool online = false;          ///< esc.Status within can.esc_status_timeout_ms
  std::uint32_t error_count = 0;
  std::int32_t rpm = 0;
  float voltage_V = 0.0F;
  float current_A = 0.0F;
  float temperature_K = 0.0F;
  std::uint8_t power_rating_pct = 0;
  std::int64_t age_ns = -1;     ///< since its last esc.Status; -1: never heard
};

}  // namespace lfc
