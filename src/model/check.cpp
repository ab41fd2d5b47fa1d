#include "lfc/model/check.hpp"

#include "lfc/model/status.hpp"

#include <sstream>

namespace lfc {
namespace {
std::string fmt(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}
}  // namespace

const char* to_string(Status s) noexcept {
  switch (s) {
    case Status::ok: return "ok";
    case Status::nonfinite_input: return "nonfinite_input";
    case Status::bad_dt: return "bad_dt";
  }
  return "unknown";
}

void Checker::fail(const std::string& key, const std::string& reason) const {
  if (section_ != nullptr) throw section_->error(key, reason);
  throw config::ConfigError(component_ + ": " + key + ": " + reason);
}

void Checker::range(const std::string& key, double v, double lo, double hi) const {
  if (!finite(v)) fail(key, fmt(v) + " is not a finite number");
  if (v < lo || v > hi) fail(key, fmt(v) + " is out of range [" + fmt(lo) + ", " + fmt(hi) + "]");
}

void Checker::range(const std::string& key, const Eigen::Vector3d& v, double lo, double hi) const {
  static const char* const axis[3] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i) {
    const std::string what = std::string(axis[i]) + " = " + fmt(v[i]);
    if (!finite(v[i])) fail(key, what + " is not a finite number");
    if (v[i] < lo || v[i] > hi) fail(key, what + " is out of range [" + fmt(lo) + ", " + fmt(hi) + "]");
  }
}

void Checker::require(bool ok, const std::string& key, const std::string& reason) const {
  if (!ok) fail(key, reason);
}

Eigen::Vector3d read_vector3(const config::Section& s, const std::string& key) {
  const auto v = s.numbers<3>(key);
  return {v[0], v[1], v[2]};
}

Eigen::Vector3d read_vector3(const config::Section& s, const std::string& key, const Eigen::Vector3d& fallback) {
  return s.has(key) ? read_vector3(s, key) : fallback;
}

}  // namespace lfc
