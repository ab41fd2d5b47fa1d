#include "lfc/mocap/filter.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace lfc::mocap {
namespace {

constexpr double kNsPerS = 1e9;
constexpr double kNsPerMs = 1e6;

std::int64_t ms_to_ns(double ms) { return static_cast<std::int64_t>(std::llround(ms * kNsPerMs)); }

void require(bool ok, const char* key, const std::string& rule) {
  if (!ok) throw config::KeyError(key, "must be " + rule);
}

bool finite(const Eigen::Vector3d& v) { return v.allFinite(); }

}  // namespace

const std::array<config::NumberKey<MocapConfig>, 15>& MocapConfig::number_keys() {
  using config::Range;
  using K = config::NumberKey<MocapConfig>;
  static const std::array<K, 15> keys{{
      {"assumed_latency_ms", &MocapConfig::assumed_latency_ms, Range{0, 500}},
      {"offset_window_s", &MocapConfig::offset_window_s, Range{0.1, 3600}},
      {"max_age_ms", &MocapConfig::max_age_ms, Range{1, 5000}},
      {"max_future_ms", &MocapConfig::max_future_ms, Range{0, 1000}},
      {"max_speed_mps", &MocapConfig::max_speed_mps, Range{0.1, 100}},
      {"max_jump_m", &MocapConfig::max_jump_m, Range{0, 10}},
      {"reacquire_after_ms", &MocapConfig::reacquire_after_ms, Range{1, 10000}},
      {"max_prediction_ms", &MocapConfig::max_prediction_ms, Range{0, 500}},
      {"kf_accel_sigma_mps2", &MocapConfig::kf_accel_sigma_mps2, Range{0.01, 1000}},
      {"kf_pos_sigma_m", &MocapConfig::kf_pos_sigma_m, Range{1e-6, 1}},
      {"rate_nominal_hz", &MocapConfig::rate_nominal_hz, Range{1, 2000}},
      {"rate_min_hz", &MocapConfig::rate_min_hz, Range{0.1, 2000}},
      {"rate_max_hz", &MocapConfig::rate_max_hz, Range{0.1, 4000}},
      {"rate_window_s", &MocapConfig::rate_window_s, Range{0.1, 60}},
      {"max_quat_norm_error", &MocapConfig::max_quat_norm_error, Range{0.001, 0.9}},
  }};
  return keys;
}

void MocapConfig::validate() const {
  config::check_numbers(*this, number_keys());
  require(rate_min_hz <= rate_nominal_hz, "rate_min_hz", "at most rate_nominal_hz");
  require(rate_max_hz >= rate_nominal_hz, "rate_max_hz", "at least rate_nominal_hz");
  require(rate_max_hz * rate_window_s < 1000.0, "rate_window_s",
          "such that rate_max_hz * rate_window_s is below 1000 (the monitor keeps 1024 stamps)");
}

void ned_to_enu(const Eigen::Vector3d& p_ned, const Eigen::Quaterniond& q_ned_frd,
                Eigen::Vector3d& p_enu, Eigen::Quaterniond& q_enu_flu) noexcept {
  // ENU from NED swaps x/y and flips z; FRD from FLU is a half turn about x.
  static const Eigen::Quaterniond q_enu_ned = [] {
    Eigen::Matrix3d r;
    r << 0, 1, 0, 1, 0, 0, 0, 0, -1;
    return Eigen::Quaterniond(r);
  }();
  static const Eigen::Quaterniond q_frd_flu(0.0, 1.0, 0.0, 0.0);  // w x y z: 180 deg about x
  p_enu = Eigen::Vector3d(p_ned.y(), p_ned.x(), -p_ned.z());
  q_enu_flu = (q_enu_ned * q_ned_frd * q_frd_flu).normalized();
}

// ---------------------------------------------------------------------------------------------

StampMapper::StampMapper(const MocapConfig& cfg)
    : mode_(cfg.stamp_mode),
      assumed_latency_ns_(ms_to_ns(cfg.assumed_latency_ms)),
      window_ns_(static_cast<std::int64_t>(cfg.offset_window_s * kNsPerS)) {}

std::int64_t StampMapper::capture_mono_ns(const RawPose& raw) noexcept {
  switch (mode_) {
    case StampMode::Synced:
      // Both local clocks read together at take: monotonic = realtime - (realtime - monotonic).
      offset_ns_ = raw.receive_mono_ns - raw.receive_realtime_ns;
      return raw.capture_realtime_ns + offset_ns_;
    case StampMode::ReceiveTime:
      offset_ns_ = 0;
      return raw.receive_mono_ns - assumed_latency_ns_;
    case StampMode::EstimateOffset: {
      // d = receive - capture = true latency + clock offset; its minimum over a window is the
      // offset plus the smallest latency, which is unobservable one way: assumed_latency adds it.
      const std::int64_t d = raw.receive_mono_ns - raw.capture_realtime_ns;
      if (!have_cur_ || raw.receive_mono_ns - bucket_start_ns_ >= window_ns_) {
        if (have_cur_) {
          min_prev_ = min_cur_;
          have_prev_ = true;
        }
        bucket_start_ns_ = raw.receive_mono_ns;
        min_cur_ = d;
        have_cur_ = true;
      } else {
        min_cur_ = std::min(min_cur_, d);
      }
      const std::int64_t m = have_prev_ ? std::min(min_cur_, min_prev_) : min_cur_;
      offset_ns_ = m - assumed_latency_ns_;
      return raw.capture_realtime_ns + offset_ns_;
    }
  }
  return raw.receive_mono_ns;
}

// ---------------------------------------------------------------------------------------------

const char* to_string(MocapVerdict v) noexcept {
  switch (v) {
    case MocapVerdict::Accepted: return "accepted";
    case MocapVerdict::Nan: return "nan";
    case MocapVerdict::Future: return "future";
    case MocapVerdict::Stale: return "stale";
    case MocapVerdict::OutOfOrder: return "out_of_order";
    case MocapVerdict::Jump: return "jump";
  }
  return "unknown";
}

void MocapCounters::count(MocapVerdict v) noexcept {
  received.fetch_add(1, std::memory_order_relaxed);
  switch (v) {
    case MocapVerdict::Accepted: accepted.fetch_add(1, std::memory_order_relaxed); break;
    case MocapVerdict::Nan: rejected_nan.fetch_add(1, std::memory_order_relaxed); break;
    case MocapVerdict::Future: rejected_future.fetch_add(1, std::memory_order_relaxed); break;
    case MocapVerdict::Stale: rejected_stale.fetch_add(1, std::memory_order_relaxed); break;
    case MocapVerdict::OutOfOrder: rejected_out_of_order.fetch_add(1, std::memory_order_relaxed); break;
    case MocapVerdict::Jump: rejected_jump.fetch_add(1, std::memory_order_relaxed); break;
  }
}

MocapValidator::MocapValidator(const MocapConfig& cfg) : cfg_(cfg) { cfg_.validate(); }

MocapVerdict MocapValidator::check(const Eigen::Vector3d& pos_W_m, const Eigen::Quaterniond& q,
                                   std::int64_t capture_mono_ns, std::int64_t receive_mono_ns) noexcept {
  if (!finite(pos_W_m) || !q.coeffs().allFinite() ||
      std::abs(q.norm() - 1.0) > cfg_.max_quat_norm_error) {
    return MocapVerdict::Nan;
  }
  const std::int64_t age_ns = receive_mono_ns - capture_mono_ns;
  if (age_ns < -ms_to_ns(cfg_.max_future_ms)) return MocapVerdict::Future;
  if (age_ns > ms_to_ns(cfg_.max_age_ms)) return MocapVerdict::Stale;
  const bool reacquire =
      !have_last_ || receive_mono_ns - last_accept_receive_ns_ > ms_to_ns(cfg_.reacquire_after_ms);
  if (!reacquire) {
    if (capture_mono_ns <= last_capture_ns_) return MocapVerdict::OutOfOrder;
    const double dt_s = static_cast<double>(capture_mono_ns - last_capture_ns_) / kNsPerS;
    if ((pos_W_m - last_pos_).norm() > cfg_.max_speed_mps * dt_s + cfg_.max_jump_m) {
      return MocapVerdict::Jump;
    }
  }
  have_last_ = true;
  last_pos_ = pos_W_m;
  last_capture_ns_ = capture_mono_ns;
  last_accept_receive_ns_ = receive_mono_ns;
  return MocapVerdict::Accepted;
}

// ---------------------------------------------------------------------------------------------

VelocityKf::VelocityKf(double accel_sigma_mps2, double pos_sigma_m)
    : q_(accel_sigma_mps2 * accel_sigma_mps2), r_(pos_sigma_m * pos_sigma_m) {
  if (!(accel_sigma_mps2 > 0.0) || !(pos_sigma_m > 0.0)) {
    throw std::invalid_argument("VelocityKf: accel_sigma_mps2 and pos_sigma_m must be > 0");
  }
}

void VelocityKf::reset(const Eigen::Vector3d& pos_W_m, std::int64_t stamp_ns) noexcept {
  pos_ = pos_W_m;
  vel_.setZero();
  for (auto& p : P_) p << r_, 0.0, 0.0, 100.0;  // velocity unknown: (10 m/s)^2
  stamp_ns_ = stamp_ns;
  initialized_ = true;
  updates_ = 0;
}

bool VelocityKf::update(const Eigen::Vector3d& pos_W_m, std::int64_t stamp_ns) noexcept {
  if (!initialized_ || stamp_ns <= stamp_ns_) {
    reset(pos_W_m, stamp_ns);
    return false;
  }
  const double dt = static_cast<double>(stamp_ns - stamp_ns_) / kNsPerS;
  Eigen::Matrix2d F;
  F << 1.0, dt, 0.0, 1.0;
  Eigen::Matrix2d Q;
  Q << dt * dt * dt * dt / 4.0, dt * dt * dt / 2.0, dt * dt * dt / 2.0, dt * dt;
  Q *= q_;
  for (int a = 0; a < 3; ++a) {
    Eigen::Vector2d x(pos_[a] + dt * vel_[a], vel_[a]);
    Eigen::Matrix2d P = F * P_[static_cast<std::size_t>(a)] * F.transpose() + Q;
    const double s = P(0, 0) + r_;
    const Eigen::Vector2d k = P.col(0) / s;
    const double innovation = pos_W_m[a] - x[0];
    x += k * innovation;
    // Joseph-free form is fine here: P stays symmetric positive definite for these sizes.
    P = (Eigen::Matrix2d::Identity() - k * Eigen::RowVector2d(1.0, 0.0)) * P;
    pos_[a] = x[0];
    vel_[a] = x[1];
    P_[static_cast<std::size_t>(a)] = 0.5 * (P + P.transpose());
  }
  stamp_ns_ = stamp_ns;
  ++updates_;
  return true;
}

// ---------------------------------------------------------------------------------------------

RateMonitor::RateMonitor(double min_hz, double max_hz, double window_s)
    : min_hz_(min_hz), max_hz_(max_hz), window_ns_(static_cast<std::int64_t>(window_s * kNsPerS)) {
  if (!(min_hz > 0.0) || !(max_hz >= min_hz) || !(window_s > 0.0)) {
    throw std::invalid_argument("RateMonitor: need 0 < min_hz <= max_hz and window_s > 0");
  }
}

bool RateMonitor::record(std::int64_t stamp_ns) noexcept {
  stamps_[head_] = stamp_ns;
  head_ = (head_ + 1) % kCap;
  if (size_ < kCap) ++size_;
  const bool was = ok_;
  ok_ = stats(stamp_ns).ok;
  return ok_ != was;
}

RateMonitor::Stats RateMonitor::stats(std::int64_t now_ns) const noexcept {
  Stats s;
  // Walk newest to oldest while inside the window.
  std::size_t n = 0;
  std::int64_t newest = 0;
  std::int64_t oldest = 0;
  std::int64_t prev = 0;
  double sum = 0.0;
  double sum2 = 0.0;
  double mn = 0.0;
  double mx = 0.0;
  for (std::size_t i = 0; i < size_; ++i) {
    const std::int64_t t = stamps_[(head_ + kCap - 1 - i) % kCap];
    if (now_ns - t > window_ns_) break;
    if (n == 0) {
      newest = t;
    } else {
      const double iv = static_cast<double>(prev - t) / kNsPerS;
      sum += iv;
      sum2 += iv * iv;
      mn = (n == 1) ? iv : std::min(mn, iv);
      mx = (n == 1) ? iv : std::max(mx, iv);
    }
    oldest = t;
    prev = t;
    ++n;
  }
  s.samples = n;
  if (n >= 2) {
    const double intervals = static_cast<double>(n - 1);
    const double span_s = static_cast<double>(newest - oldest) / kNsPerS;
    s.rate_hz = span_s > 0.0 ? intervals / span_s : 0.0;
    s.min_interval_s = mn;
    s.max_interval_s = mx;
    s.mean_interval_s = sum / intervals;
    s.jitter_s = std::sqrt(std::max(0.0, sum2 / intervals - s.mean_interval_s * s.mean_interval_s));
  }
  s.ok = s.rate_hz >= min_hz_ && s.rate_hz <= max_hz_;
  return s;
}

// ---------------------------------------------------------------------------------------------

MocapProcessor::MocapProcessor(const MocapConfig& cfg)
    : cfg_(cfg),
      mapper_(cfg),
      validator_(cfg),
      kf_(cfg.kf_accel_sigma_mps2, cfg.kf_pos_sigma_m),
      rate_(cfg.rate_min_hz, cfg.rate_max_hz, cfg.rate_window_s) {}

MocapVerdict MocapProcessor::process(const RawPose& raw, MocapState& out) noexcept {
  if (rate_.record(raw.receive_mono_ns)) rate_changed_ = true;

  Eigen::Vector3d pos = raw.pos_m;
  Eigen::Quaterniond q = raw.q;
  if (cfg_.input_frame == InputFrame::Ned && pos.allFinite() && q.coeffs().allFinite()) {
    ned_to_enu(raw.pos_m, raw.q, pos, q);
  }
  const std::int64_t capture_ns = mapper_.capture_mono_ns(raw);
  const bool had_previous = validator_.has_last();
  const std::int64_t prev_capture_ns = validator_.last_capture_ns();
  const MocapVerdict v = validator_.check(pos, q, capture_ns, raw.receive_mono_ns);
  counters_.count(v);
  if (v != MocapVerdict::Accepted) return v;

  // A gap longer than reacquire_after_ms restarts the velocity estimate.
  const bool gap = !had_previous || capture_ns - prev_capture_ns > ms_to_ns(cfg_.reacquire_after_ms);
  if (gap) {
    kf_.reset(pos, capture_ns);
  } else {
    kf_.update(pos, capture_ns);
  }

  // The math is Eigen; the sample leaves in lfc's value form (values.hpp), converted here once.
  const Eigen::Vector3d vel = kf_.vel_W_mps();
  out.measured_pos_W_m = arr(pos);
  out.q_WB = arrq(q.normalized());
  out.vel_W_mps = arr(vel);
  out.vel_valid = kf_.updates() >= 1;
  out.capture_stamp_ns = capture_ns;
  out.sent_realtime_ns = raw.capture_realtime_ns;
  out.receive_ns = raw.receive_mono_ns;
  const std::int64_t age_ns = raw.receive_mono_ns - capture_ns;
  out.age_s = static_cast<double>(age_ns) / kNsPerS;
  // The filtered position at the capture instant, then forward by the age (capped) when the
  // velocity is known: the pose the vehicle has now, not the one the cameras saw.
  Eigen::Vector3d p = kf_.pos_W_m();
  out.valid_at_ns = capture_ns;
  if (cfg_.latency_compensation && out.vel_valid && age_ns > 0) {
    const std::int64_t horizon_ns = std::min(age_ns, ms_to_ns(cfg_.max_prediction_ms));
    p += vel * (static_cast<double>(horizon_ns) / kNsPerS);
    out.valid_at_ns = capture_ns + horizon_ns;
  }
  out.pos_W_m = arr(p);
  out.seq = ++seq_;
  out.rate_hz = rate_.stats(raw.receive_mono_ns).rate_hz;
  out.rejected = counters_.received.load(std::memory_order_relaxed) - counters_.accepted.load(std::memory_order_relaxed);
  last_capture_ns_ = capture_ns;
  last_latency_ms_ = static_cast<double>(age_ns) / kNsPerMs;
  return v;
}

MocapStatusOut MocapProcessor::status(std::int64_t now_mono_ns) const noexcept {
  MocapStatusOut s;
  const RateMonitor::Stats r = rate_.stats(now_mono_ns);
  s.rate_hz = r.rate_hz;
  s.rate_ok = r.ok;
  s.age_ms = seq_ > 0 ? static_cast<double>(now_mono_ns - last_capture_ns_) / kNsPerMs : 0.0;
  s.latency_ms = last_latency_ms_;
  s.received = counters_.received.load(std::memory_order_relaxed);
  s.accepted = counters_.accepted.load(std::memory_order_relaxed);
  s.rejected_nan = counters_.rejected_nan.load(std::memory_order_relaxed);
  s.rejected_stale = counters_.rejected_stale.load(std::memory_order_relaxed);
  s.rejected_out_of_order = counters_.rejected_out_of_order.load(std::memory_order_relaxed);
  s.rejected_jump = counters_.rejected_jump.load(std::memory_order_relaxed);
  s.rejected_future = counters_.rejected_future.load(std::memory_order_relaxed);
  return s;
}

bool MocapProcessor::take_rate_change() noexcept {
  const bool c = rate_changed_;
  rate_changed_ = false;
  return c;
}

}  // namespace lfc::mocap
