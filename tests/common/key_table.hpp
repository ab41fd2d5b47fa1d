#pragma once
// Table-driven checks of a configuration struct's (key, range) table (header only, shared by the
// tests of each struct): for every key of the table, a value just past its range is refused by
// loading and by validation, the error naming the key, the value and the table's range.
//
// They cover the table's rows; that no key is missing from a table is each struct's own test: a
// file setting every key to a non-default value loads (a key outside the table would be an
// unknown key) and lands in its member (expect_members).

#include "lfc/common/config.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <map>
#include <string>

namespace lfc::test {

/// A value outside `r`: above a finite maximum, else below the minimum; an integer, and distinct
/// from the bound when printed.
inline double outside(const config::Range& r) {
  if (std::isfinite(r.max)) return r.max + std::max(1.0, std::abs(r.max));
  return r.min - std::max(1.0, std::abs(r.min));
}

template <typename T>
void set_key(T& c, const config::NumberKey<T>& k, double v) {
  c.*k.field = v;
}
template <typename T>
void set_key(T& c, const config::IntegerKey<T>& k, double v) {
  k.set(c, static_cast<std::int64_t>(std::llround(v * k.scale)));
}

template <typename T>
double get_key(const T& c, const config::NumberKey<T>& k) {
  return c.*k.field;
}
template <typename T>
double get_key(const T& c, const config::IntegerKey<T>& k) {
  return k.value_of(k.get(c));
}

/// Values for the keys of one section, and their YAML text: "a: 1\nb: 2\n", or "{a: 1, b: 2}".
using KeyValues = std::map<std::string, double>;
inline std::string yaml_lines(const KeyValues& values) {
  std::string out;
  for (const auto& [k, v] : values) out += k + ": " + config::format_number(v) + "\n";
  return out;
}
inline std::string yaml_flow(const KeyValues& values) {
  std::string out;
  for (const auto& [k, v] : values) out += (out.empty() ? "{" : ", ") + k + ": " + config::format_number(v);
  return out + "}";
}

/// Each key of `table` holds its value of `want` in `c` (loaded from yaml_lines(want) or a file
/// holding it); a key of the table that `want` lacks fails the test.
template <typename T, typename Table>
void expect_members(const T& c, const Table& table, const KeyValues& want) {
  for (const auto& k : table) {
    const auto it = want.find(k.key);
    if (it == want.end()) {
      ADD_FAILURE() << k.key << " is a key of the table that the test does not set";
      continue;
    }
    EXPECT_DOUBLE_EQ(get_key(c, k), it->second) << k.key;
  }
}

/// What a refusal of key `k` at value `v` ends with: "<path><key>: <v> is out of range <range>".
template <typename Key>
std::string refusal(const Key& k, double v, const std::string& path = "") {
  return path + k.key + ": " + config::format_number(v) + " is out of range " + k.range.text();
}

template <typename F>
std::string what_of(F&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no error)";
}

/// For each key of `table`: load(key, value text) with the value outside the key's range throws
/// an error ending in refusal(key, value, path) (path: the key path of the section, "sim.mocap.").
template <typename Table, typename Load>
void expect_loading_refuses_each_key(const Table& table, Load load, const std::string& path = "") {
  for (const auto& k : table) {
    const double v = outside(k.range);
    const std::string got = what_of([&] { load(std::string(k.key), config::format_number(v)); });
    // Appended, not `" " + refusal(...)`: GCC 12 at -O3 reports a false -Wrestrict on that
    // operator+ (GCC bug 105329).
    const std::string want = std::string(" ").append(refusal(k, v, path));
    EXPECT_TRUE(got.ends_with(want)) << k.key << ": got \"" << got << "\", want \"..." << want << "\"";
  }
}

/// For each key of `table`: validate(c) of a copy of `valid` with that member outside its range
/// throws an error ending in prefix + refusal(key, value).
template <typename T, typename Table, typename Validate>
void expect_validation_refuses_each_key(const Table& table, const T& valid, Validate validate,
                                        const std::string& prefix) {
  ASSERT_EQ(what_of([&] { validate(valid); }), "(no error)");
  for (const auto& k : table) {
    const double v = outside(k.range);
    T c = valid;
    set_key(c, k, v);
    const std::string got = what_of([&] { validate(c); });
    const std::string want = prefix + refusal(k, v);
    EXPECT_TRUE(got.ends_with(want)) << k.key << ": got \"" << got << "\", want \"..." << want << "\"";
  }
}

}  // namespace lfc::test
