#pragma once
// lfc::json: the one way lfc's programs write JSON (nlohmann::ordered_json, so keys keep the order
// they are set in and a file diffs the same from run to run).
//
// Numbers: number() is what every figure goes through. A non-finite value becomes null (a NaN
// must never make a document invalid; nlohmann's dump() would write null for it too, number()
// makes it explicit). An integral value is stored as an integer, so 0.0 prints "0" and 310.0
// "310" as the hand-written writers printed them; any other value prints in its shortest
// round-trip form. number(float) takes the float's own shortest form (0.1f prints 0.1, not
// 0.10000000149011612). Strings are escaped by nlohmann; dump() replaces bytes that are not
// UTF-8 instead of throwing.
//
// Not real-time code: building a document allocates.

#include <nlohmann/json.hpp>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

namespace lfc::json {

using Json = nlohmann::ordered_json;

/// A figure as JSON: null when not finite, an integer when integral (|v| < 2^53), else a double.
inline Json number(double v) {
  if (!std::isfinite(v)) return nullptr;
  constexpr double kExactIntegers = 9007199254740992.0;  // 2^53
  if (std::trunc(v) == v && std::fabs(v) < kExactIntegers) return static_cast<std::int64_t>(v);
  return v;
}

/// A float as JSON: the double nearest to the float's shortest decimal text, then as number().
inline Json number(float v) {
  if (!std::isfinite(v)) return nullptr;
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf - 1, v);
  *r.ptr = '\0';
  return number(std::strtod(buf, nullptr));
}

/// The document's text: indent < 0 on one line without spaces, else pretty with `indent` spaces
/// and a final newline.
inline std::string dump(const Json& doc, int indent = -1) {
  std::string text = doc.dump(indent, ' ', false, Json::error_handler_t::replace);
  if (indent >= 0) text += '\n';
  return text;
}

}  // namespace lfc::json
