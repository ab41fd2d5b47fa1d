#pragma once
// lfc::Checker: validates a component Config once, at start-up, and names the key and the range.
//
// A Config read from YAML is checked against its Section, so the error carries
// "file:line: path.key: reason"; a Config built in code (tests, tools) is checked against a
// component name: "position_controller: kp: -1 is out of range [0, 100]". One message format for
// both. Not real-time safe (throws lfc::config::ConfigError).

#include "lfc/common/config.hpp"

#include <Eigen/Core>

#include <string>

namespace lfc {

class Checker {
 public:
  explicit Checker(const config::Section& section) : section_(&section) {}
  explicit Checker(std::string component) : component_(std::move(component)) {}

  /// Throws when v is outside [lo, hi] (or not finite).
  void range(const std::string& key, double v, double lo, double hi) const;
  /// Each coefficient in [lo, hi]; the reason names the axis: "kp: z = -1 is out of range [0, 9]".
  void range(const std::string& key, const Eigen::Vector3d& v, double lo, double hi) const;
  /// Each key of `table` (a config::NumberKey or IntegerKey table of T) in its range.
  template <typename T, typename Table>
  void numbers(const T& c, const Table& table) const {
    try {
      config::check_numbers(c, table);
    } catch (const config::KeyError& e) {
      fail(e.key(), e.reason());
    }
  }
  /// Throws with `reason` when `ok` is false.
  void require(bool ok, const std::string& key, const std::string& reason) const;

 private:
  [[noreturn]] void fail(const std::string& key, const std::string& reason) const;
  const config::Section* section_ = nullptr;
  std::string component_;
};

/// Reads a 3-vector key (x, y, z), e.g. kp: [1, 1, 2].
Eigen::Vector3d read_vector3(const config::Section& s, const std::string& key);
Eigen::Vector3d read_vector3(const config::Section& s, const std::string& key, const Eigen::Vector3d& fallback);

}  // namespace lfc
