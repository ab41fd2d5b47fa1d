#pragma once
// lfc::Status: what a real-time step function did with its inputs.
//
// Every step/update of the model, control and guidance libraries returns one. On anything other
// than Status::ok the step changed nothing and its output is the last valid one (the documented
// fallback); the caller decides whether to enter a failsafe. Real-time safe (plain enum).

#include <Eigen/Core>

#include <cstdint>

namespace lfc {

enum class Status : std::uint8_t {
  ok = 0,
  nonfinite_input = 1,  ///< a NaN or infinite input was rejected; output held
  bad_dt = 2,           ///< dt_s was not finite and positive (or larger than the step allows)
};

/// A short name for logs ("ok", "nonfinite_input", "bad_dt"). RT-safe (static strings).
const char* to_string(Status s) noexcept;

/// True when every coefficient is finite. RT-safe.
template <typename Derived>
[[nodiscard]] inline bool finite(const Eigen::MatrixBase<Derived>& m) noexcept {
  return m.allFinite();
}
[[nodiscard]] inline bool finite(double v) noexcept { return v - v == 0.0; }

/// dt_s must be finite, positive and at most max_s. RT-safe.
[[nodiscard]] inline bool valid_dt(double dt_s, double max_s) noexcept {
  return finite(dt_s) && dt_s > 0.0 && dt_s <= max_s;
}

}  // namespace lfc
