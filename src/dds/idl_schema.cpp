// ros2idl schemas from the compiled-in IDL text: the root file, then its includes depth-first.
#include "lfc/dds/idl_text.hpp"
#include "lfc/mcap/ros2.hpp"

#include <set>
#include <sstream>

namespace lfc::dds {
namespace {

std::vector<std::string> includes_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    const auto a = line.find("#include \"");
    if (a != 0) continue;
    const auto b = line.find('"', 10);
    if (b != std::string::npos) out.push_back(line.substr(10, b - 10));
  }
  return out;
}

const std::string* idl_text_for(const std::string& path) {
  for (const auto& f : idl_files()) {
    if (f.path == path) return &f.text;
  }
  return nullptr;
}

void collect_deps(const std::string& path, std::vector<std::string>& order, std::set<std::string>& seen) {
  const std::string* text = idl_text_for(path);
  if (!text) return;
  for (const auto& inc : includes_of(*text)) {
    if (seen.insert(inc).second) {
      order.push_back(inc);
      collect_deps(inc, order, seen);
    }
  }
}

/// The IDL text without #include lines: the dependencies follow in the schema itself.
std::string without_includes(const std::string& text) {
  std::string out;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("#include", 0) == 0) continue;
    out += line;
    out += '\n';
  }
  return out;
}

}  // namespace

std::string ros2idl_schema(std::string_view ros_type) {
  const std::string root = std::string(ros_type) + ".idl";
  if (!idl_text_for(root)) return {};
  std::vector<std::string> order{root};
  std::set<std::string> seen{root};
  collect_deps(root, order, seen);
  std::vector<mcap::IdlDefinition> defs;
  for (const auto& path : order) defs.push_back({path.substr(0, path.size() - 4), without_includes(*idl_text_for(path))});
  return mcap::ros2idl_schema_text(defs);
}

}  // namespace lfc::dds
