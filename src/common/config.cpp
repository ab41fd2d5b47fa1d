#include "lfc/common/config.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <vector>

namespace lfc::config {
namespace {

std::string describe(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "nothing";
  if (node.IsScalar()) return "'" + node.Scalar() + "'";
  if (node.IsSequence()) return "a list";
  return "a mapping";
}

}  // namespace

std::string format_number(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

std::string Range::text() const {
  return std::string(min_open ? "(" : "[") + format_number(min) + ", " + format_number(max) + (max_open ? ")" : "]");
}

Section::Section(YAML::Node node, std::string file, std::string path)
    : node_(std::move(node)), file_(std::move(file)), path_(std::move(path)),
      used_(std::make_shared<std::set<std::string>>()) {
  if (!node_.IsMap()) {
    throw ConfigError(where(node_) + (path_.empty() ? std::string("document") : path_) +
                      ": expected a mapping, got " + describe(node_));
  }
}

Section Section::load_file(const std::string& path) {
  if (!std::filesystem::exists(path)) throw ConfigError(path + ": file not found");
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw ConfigError(path + ":" + std::to_string(e.mark.line + 1) + ": YAML syntax error: " + e.msg);
  }
  return Section(root, path, "");
}

Section Section::load_string(const std::string& text, const std::string& origin) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(origin + ":" + std::to_string(e.mark.line + 1) + ": YAML syntax error: " + e.msg);
  }
  return Section(root, origin, "");
}

std::string Section::where(const YAML::Node& node) const {
  const auto mark = node.Mark();
  if (mark.line >= 0) return file_ + ":" + std::to_string(mark.line + 1) + ": ";
  return file_ + ": ";
}

std::string Section::key_path(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

ConfigError Section::error(const std::string& key, const std::string& reason) const {
  const YAML::Node n = node_[key];
  return ConfigError(where(n.IsDefined() ? n : node_) + key_path(key) + ": " + reason);
}

bool Section::has(const std::string& key) const {
  const YAML::Node n = node_[key];
  if (n.IsDefined()) used_->insert(key);
  return n.IsDefined() && !n.IsNull();
}

YAML::Node Section::get(const std::string& key) const {
  const YAML::Node n = node_[key];
  if (!n.IsDefined() || n.IsNull()) throw error(key, "required key is missing");
  used_->insert(key);
  return n;
}

Section Section::section(const std::string& key) const {
  const YAML::Node n = get(key);
  if (!n.IsMap()) throw error(key, "expected a mapping, got " + describe(n));
  return Section(n, file_, key_path(key));
}

std::vector<Section> Section::sections(const std::string& key) const {
  const YAML::Node n = get(key);
  if (!n.IsSequence()) throw error(key, "expected a list, got " + describe(n));
  std::vector<Section> out;
  for (std::size_t i = 0; i < n.size(); ++i) {
    const std::string p = key_path(key) + "[" + std::to_string(i) + "]";
    if (!n[i].IsMap()) throw ConfigError(where(n[i]) + p + ": expected a mapping, got " + describe(n[i]));
    out.emplace_back(n[i], file_, p);
  }
  return out;
}

double Section::to_number(const YAML::Node& n, const std::string& key, Range range) const {
  if (!n.IsScalar()) throw ConfigError(where(n) + key + ": expected a number, got " + describe(n));
  double v = 0.0;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    throw ConfigError(where(n) + key + ": expected a number, got " + describe(n));
  }
  if (!std::isfinite(v)) throw ConfigError(where(n) + key + ": " + describe(n) + " is not a finite number");
  if (!range.contains(v)) throw ConfigError(where(n) + key + ": " + format_number(v) + " is out of range " + range.text());
  return v;
}

double Section::number(const std::string& key, Range range) const {
  return to_number(get(key), key_path(key), range);
}

double Section::number(const std::string& key, double fallback, Range range) const {
  return has(key) ? number(key, range) : fallback;
}

std::int64_t Section::integer(const std::string& key, Range range) const {
  const YAML::Node n = get(key);
  const double v = to_number(n, key_path(key), range);
  if (std::floor(v) != v) throw error(key, describe(n) + " is not an integer");
  return static_cast<std::int64_t>(v);
}

std::int64_t Section::integer(const std::string& key, std::int64_t fallback, Range range) const {
  return has(key) ? integer(key, range) : fallback;
}

bool Section::boolean(const std::string& key) const {
  const YAML::Node n = get(key);
  try {
    if (n.IsScalar()) return n.as<bool>();
  } catch (const YAML::Exception&) {
  }
  throw error(key, "expected true or false, got " + describe(n));
}

bool Section::boolean(const std::string& key, bool fallback) const {
  return has(key) ? boolean(key) : fallback;
}

std::string Section::text(const std::string& key) const {
  const YAML::Node n = get(key);
  if (!n.IsScalar()) throw error(key, "expected a string, got " + describe(n));
  return n.Scalar();
}

std::string Section::text(const std::string& key, const std::string& fallback) const {
  return has(key) ? text(key) : fallback;
}

std::string Section::choice(const std::string& key, const std::vector<std::string>& allowed) const {
  const std::string v = text(key);
  for (const auto& a : allowed) {
    if (a == v) return v;
  }
  std::string list;
  for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
  throw error(key, "'" + v + "' is not one of: " + list);
}

std::string Section::choice(const std::string& key, const std::string& fallback,
                            const std::vector<std::string>& allowed) const {
  return has(key) ? choice(key, allowed) : fallback;
}

std::vector<double> Section::number_list(const std::string& key, std::size_t length, Range range) const {
  const YAML::Node n = get(key);
  if (!n.IsSequence()) throw error(key, "expected a list of numbers, got " + describe(n));
  if (length != 0 && n.size() != length) {
    throw error(key, "expected " + std::to_string(length) + " numbers, got " + std::to_string(n.size()));
  }
  std::vector<double> out;
  for (std::size_t i = 0; i < n.size(); ++i) {
    out.push_back(to_number(n[i], key_path(key) + "[" + std::to_string(i) + "]", range));
  }
  return out;
}

void Section::finish() const {
  for (const auto& kv : node_) {
    const std::string k = kv.first.as<std::string>();
    if (used_->count(k) == 0) throw ConfigError(where(kv.first) + key_path(k) + ": unknown key");
  }
}

std::string data_dir() {
  namespace fs = std::filesystem;
  const char* env = std::getenv("LFC_DATA_DIR");
  if (env != nullptr && *env != '\0') return env;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return "/usr/share/lfc";
  return (exe.parent_path().parent_path() / "share" / "lfc").string();
}

std::string resolve_named_file(const std::string& name, const std::string& sub, const std::string& referring_file,
                               const std::string& key) {
  namespace fs = std::filesystem;
  const fs::path beside = referring_file.empty() ? fs::path() : fs::path(referring_file).parent_path();
  const std::string where = referring_file.empty() ? key : referring_file + ": " + key;
  if (name.find('/') != std::string::npos || name.ends_with(".yaml")) {
    fs::path p(name);
    if (p.is_relative() && !fs::exists(p)) p = beside / name;
    if (fs::exists(p)) return p.string();
    throw ConfigError(where + ": file '" + name + "' not found");
  }
  std::vector<fs::path> tried;
  const auto add = [&tried](const fs::path& p) {
    if (std::find(tried.begin(), tried.end(), p) == tried.end()) tried.push_back(p);
  };
  if (!referring_file.empty()) {
    add(beside / sub / (name + ".yaml"));
    add(beside.parent_path() / sub / (name + ".yaml"));
  }
  add(fs::path(data_dir()) / sub / (name + ".yaml"));
  std::string list;
  for (const fs::path& p : tried) {
    if (fs::exists(p)) return p.string();
    list += (list.empty() ? "" : ", ") + p.string();
  }
  throw ConfigError(where + ": '" + name + "' is neither a file nor a name in " + sub + " (tried " + list + ")");
}

}  // namespace lfc::config
