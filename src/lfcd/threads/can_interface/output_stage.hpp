#pragma once
// OutputStage: what the CAN interface sends this cycle, decided as a pure step; the shell
// (can_interface.hpp) does the sending.
//
//   killed, shutting down, no command yet, or disarmed   -> the explicit stop
//   output_mode attitude                                   -> lfc.AttitudeSetpoint from the
//        command's Z-Y-X Euler angles (ENU/FLU, converted to NED/FRD) and thrust fraction; on the
//        ground (idle) the thrust is can.idle_command
//   output_mode motors                                     -> esc.RawCommand: on the ground
//        can.idle_command for every ESC; in flight lfc::control::AttitudeController toward the
//        commanded attitude, mixed by lfc::model::Mixer, each motor's 0..1 command scaled to
//        0..8191. Its attitude source: the latest ahrs.Solution (NED/FRD, converted) while it
//        is fresh (the shell passes none when it is older than can.ahrs_timeout_ms); otherwise
//        the mocap orientation the command was built on (100 Hz), with the body rate from
//        consecutive mocap samples (MocapRate), while the state machine lands the vehicle
// The attitude controller is reset whenever the stop is sent. dt is the time between steps,
// clamped to [0.1, 50] ms (2.5 ms on the first step).
//
// Threading: one caller. RT-safe: no allocation, locks, I/O or clock reads.

#include "lfc/can/dronecan/messages.hpp"
#include "lfc/control/attitude_controller.hpp"
#include "lfc/lfcd/stage_config.hpp"
#include "lfc/lfcd/shared_state.hpp"
#include "lfc/model/mixer.hpp"

#include <array>
#include <cstdint>

namespace lfc::lfcd {

struct OutputInputs {
  const AttitudeCommand* command = nullptr;  ///< the newest command; null: none yet
  OutputOverride override{};
  const dronecan::AhrsSolution* ahrs = nullptr;  ///< motors mode: the latest solution if fresh (null: none)
};

/// Which attitude the motors-mode loop flew on this cycle.
enum class AttitudeSource : std::uint8_t { kNone, kAhrs, kMocap };

/// The body rate (FLU, rad/s) from consecutive mocap orientations: q_k = q_{k-1} exp(w dt / 2),
/// so w = 2 log(q_{k-1}^-1 q_k) / dt over the capture stamps' dt; held between samples; zero
/// after a gap longer than kMaxGapNs (no rate from samples that far apart). RT-safe.
class MocapRate {
 public:
  static constexpr std::int64_t kMaxGapNs = 100'000'000;
  const Eigen::Vector3d& update(const Eigen::Quaterniond& q_WB, std::int64_t capture_ns) noexcept;
  void reset() noexcept { *this = MocapRate{}; }

 private:
  Eigen::Quaterniond q_prev_ = Eigen::Quaterniond::Identity();
  std::int64_t prev_ns_ = 0;
  Eigen::Vector3d w_B_ = Eigen::Vector3d::Zero();
};

struct OutputDecision {
  enum class Send : std::uint8_t { kStop, kAttitudeSetpoint, kRawCommand };
  Send send = Send::kStop;
  dronecan::AttitudeSetpoint setpoint{};     ///< kAttitudeSetpoint
  std::array<std::int16_t, kMaxEscs> raw{};  ///< kRawCommand: raw[0..raw_count)
  std::size_t raw_count = 0;
  AttitudeSource attitude_source = AttitudeSource::kNone;  ///< kRawCommand in flight
};

class OutputStage {
 public:
  explicit OutputStage(const StageConfig& config);
  /// The decision at now_ns (CLOCK_MONOTONIC). Valid until the next step. RT-safe.
  const OutputDecision& step(const OutputInputs& in, std::int64_t now_ns) noexcept;

 private:
  void motors(const AttitudeCommand& c, const dronecan::AhrsSolution* a, double dt_s) noexcept;

  const StageConfig& cfg_;
  control::AttitudeController attitude_;
  model::Mixer mixer_;
  model::MixerOutput mix_{};
  MocapRate mocap_rate_;
  OutputDecision out_{};
  std::int64_t last_step_ns_ = 0;
};

}  // namespace lfc::lfcd
