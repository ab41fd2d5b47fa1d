#pragma once
// lfc::config: the one way components read YAML configuration.
//
// Every key is checked once, at start-up, never in a loop. A bad file ends in ConfigError whose
// message names the file, the line, the key path and the reason, e.g.
//   config/lfcd.yaml:12: position.max_tilt_deg: 95 is out of range [0, 60]
// Unknown keys are errors too (a typo must not silently leave a default in place): a Section
// remembers which keys were read and finish() rejects the rest.
//
// Not real-time safe (allocates, throws): use it before the threads start.

#include <yaml-cpp/yaml.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace lfc::config {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Allowed values of a number: [min, max], or open at a bound, e.g. (0, 5000] with min_open.
struct Range {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_open = false;
  bool max_open = false;

  [[nodiscard]] bool contains(double v) const noexcept {
    return (min_open ? v > min : v >= min) && (max_open ? v < max : v <= max);
  }
  /// "[0, 500]", "(0, 5000]", ...
  [[nodiscard]] std::string text() const;
};

/// A value that breaks a rule of a configuration struct, naming the key it came from. Thrown by
/// validate() functions; a loader turns it into the ConfigError at that key's line
/// (Section::checked). what() is "key: reason".
class KeyError : public std::invalid_argument {
 public:
  KeyError(std::string key, const std::string& reason)
      : std::invalid_argument(key + ": " + reason), key_(std::move(key)), reason_(reason) {}
  [[nodiscard]] const std::string& key() const noexcept { return key_; }
  [[nodiscard]] const std::string& reason() const noexcept { return reason_; }

 private:
  std::string key_;
  std::string reason_;
};

/// Whether loading needs a key of a table to be present.
enum class Presence { kOptional, kRequired };

/// One number key of configuration struct T: its name in YAML (and in errors), the member it
/// fills and its range. A struct's table of these is the one place its ranges are written:
/// loading (read_numbers) and validate() (check_numbers) both use it.
template <typename T>
struct NumberKey {
  const char* key;
  double T::*field;
  Range range;
  Presence presence = Presence::kOptional;  // kRequired: a file without the key is refused
};

/// One integer key of T, whatever the member's integer type (make it with integer_key<&T::m>).
/// The range is of the key's value, in the key's unit; the member holds round(value * scale), e.g.
/// period_us fills period_ns with scale 1000. With scale 1 the value must be an integer.
template <typename T>
struct IntegerKey {
  const char* key;
  std::int64_t (*get)(const T&);
  void (*set)(T&, std::int64_t);
  Range range;
  double scale = 1.0;
  Presence presence = Presence::kOptional;

  /// The key's value that member value `v` stands for.
  [[nodiscard]] double value_of(std::int64_t v) const noexcept { return static_cast<double>(v) / scale; }
};

namespace detail {
template <typename M>
struct MemberOf;
template <typename C, typename F>
struct MemberOf<F C::*> {
  using Class = C;
  using Field = F;
};
}  // namespace detail

/// The IntegerKey of member `Member`, e.g. integer_key<&ThreadConfig::stack_kib>("stack_kib", Range{64, 65536}).
template <auto Member, typename T = typename detail::MemberOf<decltype(Member)>::Class>
IntegerKey<T> integer_key(const char* key, Range range, double scale = 1.0, Presence presence = Presence::kOptional) {
  using F = typename detail::MemberOf<decltype(Member)>::Field;
  static_assert(std::is_integral_v<F>, "integer_key needs an integer member; use NumberKey for a double");
  return {key, [](const T& c) { return static_cast<std::int64_t>(c.*Member); },
          [](T& c, std::int64_t v) { c.*Member = static_cast<F>(v); }, range, scale, presence};
}

/// A mapping in a YAML document, with the file and key path it came from.
class Section {
 public:
  /// Parses a file; throws ConfigError naming the file on a missing file or a syntax error.
  static Section load_file(const std::string& path);
  /// Parses text (tests, embedded defaults); `origin` stands in for the file name in errors.
  static Section load_string(const std::string& text, const std::string& origin);

  Section(YAML::Node node, std::string file, std::string path);

  [[nodiscard]] bool has(const std::string& key) const;
  [[nodiscard]] const std::string& file() const { return file_; }
  [[nodiscard]] const std::string& path() const { return path_; }

  /// A nested mapping; required unless has() was checked.
  [[nodiscard]] Section section(const std::string& key) const;
  /// A sequence of mappings.
  [[nodiscard]] std::vector<Section> sections(const std::string& key) const;

  [[nodiscard]] double number(const std::string& key, Range range = {}) const;
  [[nodiscard]] double number(const std::string& key, double fallback, Range range) const;
  [[nodiscard]] std::int64_t integer(const std::string& key, Range range = {}) const;
  [[nodiscard]] std::int64_t integer(const std::string& key, std::int64_t fallback, Range range) const;
  [[nodiscard]] bool boolean(const std::string& key) const;
  [[nodiscard]] bool boolean(const std::string& key, bool fallback) const;
  [[nodiscard]] std::string text(const std::string& key) const;
  [[nodiscard]] std::string text(const std::string& key, const std::string& fallback) const;
  /// A string that must be one of `allowed`.
  [[nodiscard]] std::string choice(const std::string& key, const std::vector<std::string>& allowed) const;
  [[nodiscard]] std::string choice(const std::string& key, const std::string& fallback,
                                   const std::vector<std::string>& allowed) const;
  /// A fixed-length numeric list, e.g. position_m: [0, 0, 1.5].
  template <std::size_t N>
  [[nodiscard]] std::array<double, N> numbers(const std::string& key, Range range = {}) const {
    const auto v = number_list(key, N, range);
    std::array<double, N> out{};
    for (std::size_t i = 0; i < N; ++i) out[i] = v[i];
    return out;
  }
  template <std::size_t N>
  [[nodiscard]] std::array<double, N> numbers(const std::string& key, std::array<double, N> fallback,
                                              Range range) const {
    return has(key) ? numbers<N>(key, range) : fallback;
  }
  /// A numeric list of any length (or exactly `length` when non-zero).
  [[nodiscard]] std::vector<double> number_list(const std::string& key, std::size_t length = 0,
                                                Range range = {}) const;

  /// Throws naming every key of this mapping that no accessor read.
  void finish() const;

  /// Builds the error for `key` of this section: "file:line: path.key: reason".
  [[nodiscard]] ConfigError error(const std::string& key, const std::string& reason) const;

 private:
  [[nodiscard]] YAML::Node get(const std::string& key) const;
  [[nodiscard]] std::string where(const YAML::Node& node) const;
  [[nodiscard]] std::string key_path(const std::string& key) const;
  [[nodiscard]] double to_number(const YAML::Node& node, const std::string& key, Range range) const;

  YAML::Node node_;
  std::string file_;
  std::string path_;
  std::shared_ptr<std::set<std::string>> used_;
};

/// Reads one key of a table into `c`, checked against its range; an optional key that `s` lacks
/// leaves c's value. Not RT-safe.
template <typename T>
void read_key(const Section& s, T& c, const NumberKey<T>& k) {
  c.*k.field = k.presence == Presence::kRequired ? s.number(k.key, k.range) : s.number(k.key, c.*k.field, k.range);
}
template <typename T>
void read_key(const Section& s, T& c, const IntegerKey<T>& k) {
  if (!s.has(k.key) && k.presence == Presence::kOptional) return;
  k.set(c, k.scale == 1.0 ? s.integer(k.key, k.range)
                          : static_cast<std::int64_t>(std::llround(s.number(k.key, k.range) * k.scale)));
}

/// Reads every key of `table` (NumberKeys or IntegerKeys of T) with read_key. Not RT-safe.
template <typename Table, typename T>
void read_numbers(const Section& s, T& c, const Table& table) {
  for (const auto& k : table) read_key(s, c, k);
}

/// The row of `table` named `key`, or nullptr.
template <typename Key, std::size_t N>
const Key* find_key(const std::array<Key, N>& table, const std::string& key) {
  for (const Key& k : table) {
    if (key == k.key) return &k;
  }
  return nullptr;
}

/// Throws KeyError for the first member of `c` outside its range in `table`. Not RT-safe.
template <typename T, std::size_t N>
void check_numbers(const T& c, const std::array<NumberKey<T>, N>& table);
template <typename T, std::size_t N>
void check_numbers(const T& c, const std::array<IntegerKey<T>, N>& table);

/// Runs `validate` (a validate() that throws KeyError); a KeyError becomes the ConfigError at
/// that key's line in `s`. Not RT-safe.
template <typename F>
void validate_keys(const Section& s, F&& validate) {
  try {
    validate();
  } catch (const KeyError& e) {
    throw s.error(e.key(), e.reason());
  }
}

/// "1.5", "5000", "1e-06": how numbers appear in configuration errors.
std::string format_number(double v);

namespace detail {
inline void check_number(const char* key, double v, const Range& range) {
  if (!range.contains(v)) throw KeyError(key, format_number(v) + " is out of range " + range.text());
}
}  // namespace detail

template <typename T, std::size_t N>
void check_numbers(const T& c, const std::array<NumberKey<T>, N>& table) {
  for (const NumberKey<T>& k : table) detail::check_number(k.key, c.*k.field, k.range);
}

template <typename T, std::size_t N>
void check_numbers(const T& c, const std::array<IntegerKey<T>, N>& table) {
  for (const IntegerKey<T>& k : table) detail::check_number(k.key, k.value_of(k.get(c)), k.range);
}

/// The folder of lfc's installed data (gains, vehicles, scenarios, sim-scenarios, qos, the plot
/// script): $LFC_DATA_DIR when set, else `share/lfc` beside the running program's `bin/`
/// (/usr/bin/lfcd -> /usr/share/lfc; build/<preset>/bin/lfcd -> build/<preset>/share/lfc, which
/// the build fills with links to the checkout's config/). Never a path compiled in.
std::string data_dir();

/// Resolves `name`, the value of `key` in `referring_file`:
///   a path (contains '/' or ends in .yaml): as given, else relative to the referring file;
///   a name like "ardrone2": NAME.yaml in `sub` ("vehicles") beside the referring file, in `sub`
///   of the referring file's parent folder, then in data_dir()/sub.
/// Throws ConfigError naming the referring file, the key and every place tried.
std::string resolve_named_file(const std::string& name, const std::string& sub, const std::string& referring_file,
                               const std::string& key);

}  // namespace lfc::config
