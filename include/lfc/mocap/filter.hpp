#pragma once
// Mocap input processing, pure (no DDS, no clock reads): the mocap RT thread's arithmetic,
// tested without a network.
//
//   RawPose (as received: header stamp, ENU or NED) ─► frame conversion (NED only) ─►
//   StampMapper (capture stamp -> CLOCK_MONOTONIC) ─► MocapValidator (NaN, future, stale,
//   out-of-order, implausible jump) ─► VelocityKf (constant-velocity Kalman filter per axis) ─►
//   latency compensation (predict forward by the measured age) ─► MocapState (values.hpp)
//   RateMonitor watches the arrival rate alongside.
//
// Threading: each object belongs to one thread (the mocap RT thread). MocapCounters are
// atomics so another thread (health telemetry) may read them at any time.
// Every method here is RT-safe (no allocation, no lock, no exception) except constructors,
// which validate their Config and throw std::invalid_argument naming the bad field.

#include "lfc/common/config.hpp"
#include "lfc/common/eigen_edge.hpp"
#include "lfc/common/values.hpp"

#include <array>
#include <atomic>
#include <cstdint>

namespace lfc::mocap {

/// How header stamps relate to the local clock.
enum class StampMode : std::uint8_t {
  /// The sender's CLOCK_REALTIME is synchronized with ours (same host, NTP or PTP): capture
  /// stamps are mapped with the local realtime-monotonic offset. The default.
  Synced,
  /// Clocks are not synchronized: the offset is estimated as the minimum of
  /// (receive - capture) over a window, plus assumed_latency_ms.
  EstimateOffset,
  /// Header stamps are ignored: capture = receive - assumed_latency_ms (drivers that stamp
  /// with zero or nonsense).
  ReceiveTime,
};

enum class InputFrame : std::uint8_t {
  Enu,  // ROS convention: world ENU, body FLU (vrpn_mocap, mocap4ros2, motion_capture_tracking)
  Ned,  // world NED, body FRD: converted here, at the boundary, and nowhere else
};

struct MocapConfig {
  InputFrame input_frame = InputFrame::Enu;
  StampMode stamp_mode = StampMode::Synced;
  double assumed_latency_ms = 0.0;     // EstimateOffset / ReceiveTime: latency added to the estimate
  double offset_window_s = 10.0;       // EstimateOffset: the minimum filter's window
  double max_age_ms = 100.0;           // older at receive: rejected as stale
  double max_future_ms = 5.0;          // capture later than receive by more: rejected as future
  double max_speed_mps = 10.0;         // implausible-jump test: |dp| > max_speed*dt + max_jump_m
  double max_jump_m = 0.2;
  double reacquire_after_ms = 250.0;   // after this long without an accepted sample, any finite
                                       // pose is accepted (restarts the filter)
  bool latency_compensation = true;    // predict pos_W_m forward to the receive instant
  double max_prediction_ms = 50.0;     // cap on the prediction horizon
  double kf_accel_sigma_mps2 = 8.0;    // process noise: white acceleration std dev
  double kf_pos_sigma_m = 0.002;       // measurement noise std dev
  double rate_nominal_hz = 100.0;
  double rate_min_hz = 80.0;           // rate monitor band (Crazyswarm2's 80-120 Hz)
  double rate_max_hz = 120.0;
  double rate_window_s = 1.0;
  double max_quat_norm_error = 0.1;    // | |q| - 1 | above this: rejected as invalid (NaN counter)

  /// Every number key with its range: the one table that loading (dds.mocap in the daemon's
  /// configuration) and validate() share.
  static const std::array<config::NumberKey<MocapConfig>, 15>& number_keys();
  /// Throws lfc::config::KeyError (a std::invalid_argument) naming the first bad key and why.
  void validate() const;
};

/// Reads a MocapConfig from a `mocap` section (keys = field names, ranges from number_keys())
/// and validates it; errors are ConfigErrors at the key's line. Not RT-safe.
MocapConfig config_from_section(const config::Section& s);

/// A pose as it came off DDS, before any processing.
struct RawPose {
  Eigen::Vector3d pos_m = Eigen::Vector3d::Zero();  // in the input frame
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();  // input world from input body, w x y z
  std::int64_t capture_realtime_ns = 0;  // header.stamp
  std::int64_t receive_mono_ns = 0;      // CLOCK_MONOTONIC at take
  std::int64_t receive_realtime_ns = 0;  // CLOCK_REALTIME at take (for the clock offset)
};

/// NED/FRD to ENU/FLU. RT-safe.
void ned_to_enu(const Eigen::Vector3d& p_ned, const Eigen::Quaterniond& q_ned_frd,
                Eigen::Vector3d& p_enu, Eigen::Quaterniond& q_enu_flu) noexcept;

/// Maps capture stamps (sender clock) to local CLOCK_MONOTONIC.
class StampMapper {
 public:
  explicit StampMapper(const MocapConfig& cfg);
  /// Returns the capture instant on CLOCK_MONOTONIC for `raw`. RT-safe.
  [[nodiscard]] std::int64_t capture_mono_ns(const RawPose& raw) noexcept;
  /// Current estimate of (local monotonic - sender stamp) in ns. RT-safe.
  [[nodiscard]] std::int64_t offset_ns() const noexcept { return offset_ns_; }

 private:
  StampMode mode_;
  std::int64_t assumed_latency_ns_;
  std::int64_t window_ns_;
  std::int64_t offset_ns_ = 0;
  // EstimateOffset: minimum over the current and the previous window (a two-bucket minimum
  // filter: bounded memory, forgets an old minimum within two windows).
  std::int64_t bucket_start_ns_ = 0;
  std::int64_t min_cur_ = 0;
  std::int64_t min_prev_ = 0;
  bool have_cur_ = false;
  bool have_prev_ = false;
};

enum class MocapVerdict : std::uint8_t { Accepted, Nan, Future, Stale, OutOfOrder, Jump };
[[nodiscard]] const char* to_string(MocapVerdict v) noexcept;

/// Counters, readable from any thread (relaxed atomics).
struct MocapCounters {
  std::atomic<std::uint64_t> received{0};
  std::atomic<std::uint64_t> accepted{0};
  std::atomic<std::uint64_t> rejected_nan{0};
  std::atomic<std::uint64_t> rejected_future{0};
  std::atomic<std::uint64_t> rejected_stale{0};
  std::atomic<std::uint64_t> rejected_out_of_order{0};
  std::atomic<std::uint64_t> rejected_jump{0};
  void count(MocapVerdict v) noexcept;
};

/// Per-sample plausibility checks on ENU poses with monotonic capture stamps.
class MocapValidator {
 public:
  explicit MocapValidator(const MocapConfig& cfg);
  /// Classifies one sample; remembers it as the last accepted one when Accepted. RT-safe.
  [[nodiscard]] MocapVerdict check(const Eigen::Vector3d& pos_W_m, const Eigen::Quaterniond& q,
                                   std::int64_t capture_mono_ns, std::int64_t receive_mono_ns) noexcept;
  [[nodiscard]] bool has_last() const noexcept { return have_last_; }
  [[nodiscard]] std::int64_t last_capture_ns() const noexcept { return last_capture_ns_; }

 private:
  MocapConfig cfg_;
  bool have_last_ = false;
  Eigen::Vector3d last_pos_ = Eigen::Vector3d::Zero();
  std::int64_t last_capture_ns_ = 0;
  std::int64_t last_accept_receive_ns_ = 0;
};

/// Constant-velocity Kalman filter, one independent 2-state (position, velocity) filter per
/// axis. Process model: white acceleration noise of std dev sigma_a (discretized:
/// Q = sigma_a^2 [dt^4/4 dt^3/2; dt^3/2 dt^2]); measurement: position with std dev sigma_p.
/// Stamps are capture instants, so the estimate is not smeared by network jitter.
class VelocityKf {
 public:
  VelocityKf(double accel_sigma_mps2, double pos_sigma_m);
  /// Resets to `pos_W_m` with zero velocity and a wide velocity variance. RT-safe.
  void reset(const Eigen::Vector3d& pos_W_m, std::int64_t stamp_ns) noexcept;
  /// Predicts to stamp_ns and fuses the measurement. Returns false (and resets) when the stamp
  /// is not after the last one. RT-safe.
  bool update(const Eigen::Vector3d& pos_W_m, std::int64_t stamp_ns) noexcept;
  [[nodiscard]] const Eigen::Vector3d& pos_W_m() const noexcept { return pos_; }
  [[nodiscard]] const Eigen::Vector3d& vel_W_mps() const noexcept { return vel_; }
  [[nodiscard]] std::int64_t stamp_ns() const noexcept { return stamp_ns_; }
  [[nodiscard]] bool initialized() const noexcept { return initialized_; }
  [[nodiscard]] std::uint64_t updates() const noexcept { return updates_; }

 private:
  double q_;  // sigma_a^2
  double r_;  // sigma_p^2
  Eigen::Vector3d pos_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d vel_ = Eigen::Vector3d::Zero();
  std::array<Eigen::Matrix2d, 3> P_{};
  std::int64_t stamp_ns_ = 0;
  bool initialized_ = false;
  std::uint64_t updates_ = 0;
};

/// Arrival-rate monitor over a sliding window of arrival stamps (fixed ring of 1024 entries).
/// Also used by `lfc-topic hz`.
class RateMonitor {
 public:
  struct Stats {
    double rate_hz = 0.0;        // (n-1) / span over the window
    double min_interval_s = 0.0;
    double max_interval_s = 0.0;
    double mean_interval_s = 0.0;
    double jitter_s = 0.0;       // standard deviation of the intervals
    std::size_t samples = 0;     // in the window
    bool ok = false;             // rate inside [min_hz, max_hz]
  };
  RateMonitor(double min_hz, double max_hz, double window_s);
  /// Records one arrival. Returns true when `ok` changed (a warning or a recovery to report
  /// from a non-RT thread). RT-safe.
  bool record(std::int64_t stamp_ns) noexcept;
  /// Stats of the window ending at `now_ns` (arrivals older than the window are dropped, so a
  /// silent input decays to rate 0). RT-safe; O(window samples).
  [[nodiscard]] Stats stats(std::int64_t now_ns) const noexcept;
  [[nodiscard]] bool ok() const noexcept { return ok_; }

 private:
  static constexpr std::size_t kCap = 1024;
  double min_hz_;
  double max_hz_;
  std::int64_t window_ns_;
  std::array<std::int64_t, kCap> stamps_{};
  std::size_t head_ = 0;  // next write
  std::size_t size_ = 0;
  bool ok_ = false;
};

/// Mocap input counters and rates (lfc_msgs/msg/MocapStatus).
struct MocapStatusOut {
  double rate_hz = 0.0;
  bool rate_ok = false;
  double age_ms = 0.0;
  double latency_ms = 0.0;
  std::uint64_t received = 0;
  std::uint64_t accepted = 0;
  std::uint64_t rejected_nan = 0;
  std::uint64_t rejected_stale = 0;
  std::uint64_t rejected_out_of_order = 0;
  std::uint64_t rejected_jump = 0;
  std::uint64_t rejected_future = 0;
};

/// The whole chain for one rigid body. RT-safe after construction.
class MocapProcessor {
 public:
  explicit MocapProcessor(const MocapConfig& cfg);
  /// Processes one raw pose; fills `out` and returns Accepted, or returns the rejection reason
  /// and leaves `out` untouched. Counters and the rate monitor are updated either way.
  MocapVerdict process(const RawPose& raw, MocapState& out) noexcept;
  /// Snapshot for rt/lfc/health at `now_mono_ns`; callable from the owning thread only
  /// (counters alone may be read anywhere through counters()).
  [[nodiscard]] MocapStatusOut status(std::int64_t now_mono_ns) const noexcept;
  [[nodiscard]] const MocapCounters& counters() const noexcept { return counters_; }
  [[nodiscard]] const RateMonitor& rate() const noexcept { return rate_; }
  /// True once after the rate went out of or back into the band (log it off the RT thread).
  [[nodiscard]] bool take_rate_change() noexcept;
  [[nodiscard]] const MocapConfig& config() const noexcept { return cfg_; }

 private:
  MocapConfig cfg_;
  StampMapper mapper_;
  MocapValidator validator_;
  VelocityKf kf_;
  RateMonitor rate_;
  MocapCounters counters_;
  bool rate_changed_ = false;
  std::uint64_t seq_ = 0;
  std::int64_t last_capture_ns_ = 0;
  double last_latency_ms_ = 0.0;
};

}  // namespace lfc::mocap
