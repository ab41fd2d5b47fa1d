#include "lfc/can/dronecan/dsdl_signature.hpp"

#include <cctype>
#include <sstream>
#include <stdexcept>

#include "lfc/can/dronecan/crc.hpp"

namespace lfc::dronecan {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front())) != 0) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back())) != 0) s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> split_ws(std::string_view s) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i])) != 0) ++i;
    const std::size_t start = i;
    while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i])) == 0) ++i;
    if (i > start) out.push_back(s.substr(start, i - start));
  }
  return out;
}

bool has_bit_suffix(std::string_view t, std::string_view prefix) {
  if (t.size() <= prefix.size() || t.substr(0, prefix.size()) != prefix) return false;
  for (char c : t.substr(prefix.size())) {
    if (std::isdigit(static_cast<unsigned char>(c)) == 0) return false;
  }
  return true;
}

bool is_primitive(std::string_view t) {
  return t == "bool" || has_bit_suffix(t, "uint") || has_bit_suffix(t, "int") || has_bit_suffix(t, "float");
}

}  // namespace

DsdlDefinition normalize_dsdl(std::string_view full_name, std::string_view text) {
  DsdlDefinition def;
  def.full_name = std::string(full_name);
  const std::size_t dot = full_name.rfind('.');
  const std::string ns = dot == std::string_view::npos ? std::string() : std::string(full_name.substr(0, dot));
  std::ostringstream out;
  out << full_name;
  std::size_t line_no = 0;
  std::size_t pos = 0;
  auto fail = [&](const std::string& why) {
    throw std::invalid_argument(std::string(full_name) + ":" + std::to_string(line_no) + ": " + why);
  };
  while (pos <= text.size()) {
    const std::size_t nl = text.find('\n', pos);
    std::string_view line = text.substr(pos, nl == std::string_view::npos ? std::string_view::npos : nl - pos);
    pos = nl == std::string_view::npos ? text.size() + 1 : nl + 1;
    ++line_no;
    const std::size_t hash = line.find('#');
    if (hash != std::string_view::npos) line = line.substr(0, hash);
    line = trim(line);
    if (line.empty()) continue;
    if (line == "---") fail("service definitions are not supported");
    if (line == "@union") {
      out << "\n@union";
      continue;
    }
    // Constants ("type NAME = value") do not enter the signature; "<=" inside [] is an array bound.
    const std::size_t close = line.rfind(']');
    if (line.find('=', close == std::string_view::npos ? 0 : close) != std::string_view::npos) continue;
    std::vector<std::string_view> tok = split_ws(line);
    std::string cast = "saturated";
    if (!tok.empty() && (tok[0] == "saturated" || tok[0] == "truncated")) {
      cast = std::string(tok[0]);
      tok.erase(tok.begin());
    }
    if (tok.empty() || tok.size() > 2) fail("expected '[cast] type name', got '" + std::string(line) + "'");
    std::string_view type = tok[0];
    std::string array;
    const std::size_t br = type.find('[');
    if (br != std::string_view::npos) {
      if (type.back() != ']') fail("bad array type '" + std::string(type) + "'");
      std::string_view inner = type.substr(br + 1, type.size() - br - 2);
      type = type.substr(0, br);
      // Built by append, not `"[" + std::string(...)`: GCC 12 at -O3 reports a false
      // -Wrestrict on the operator+ form (GCC bug 105329).
      if (inner.substr(0, 2) == "<=") {
        array.append("[<=").append(inner.substr(2)).append("]");
      } else if (inner.substr(0, 1) == "<") {
        const long n = std::stol(std::string(inner.substr(1)));
        array.append("[<=").append(std::to_string(n - 1)).append("]");
      } else {
        array.append("[").append(inner).append("]");
      }
    }
    if (has_bit_suffix(type, "void")) {
      if (tok.size() != 1 || !array.empty()) fail("a void field takes no name and no array");
      out << "\n" << type;
      continue;
    }
    if (tok.size() != 2) fail("field '" + std::string(line) + "' has no name");
    std::string type_norm;
    if (is_primitive(type)) {
      type_norm = cast + " " + std::string(type);
    } else {
      std::string nested = type.find('.') == std::string_view::npos && !ns.empty() ? ns + "." + std::string(type)
                                                                                   : std::string(type);
      def.nested.push_back(nested);
      type_norm = nested;
    }
    out << "\n" << type_norm << array << " " << tok[1];
  }
  def.normalized = out.str();
  return def;
}

std::uint64_t dsdl_signature(const DsdlDefinition& def) noexcept { return crc64_we(def.normalized); }

std::uint64_t data_type_signature(const DsdlDefinition& def, std::span<const std::uint64_t> nested_signatures) {
  if (nested_signatures.size() != def.nested.size()) {
    throw std::invalid_argument(def.full_name + ": " + std::to_string(def.nested.size()) +
                                " nested types need as many signatures, got " +
                                std::to_string(nested_signatures.size()));
  }
  Crc64We sig(dsdl_signature(def));
  for (std::uint64_t nested : nested_signatures) {
    const std::uint64_t so_far = sig.value();
    sig.add_u64_le(nested);
    sig.add_u64_le(so_far);
  }
  return sig.value();
}

}  // namespace lfc::dronecan
