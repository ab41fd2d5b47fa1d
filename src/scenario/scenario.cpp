#include "lfc/scenario/scenario.hpp"

namespace lfc::scenario {
namespace {
std::string folder(const char* sub) { return std::string(LFC_SOURCE_DIR) + "/config/" + sub; }
}  // namespace

GainSet GainSet::from_section(const config::Section& s) {
  GainSet g;
  g.position = control::PositionConfig::from_section(s.section("position"));
  g.attitude = control::AttitudeConfig::from_section(s.section("attitude"));
  g.lfc = guidance::LfcConfig::from_section(s.has("lfc") ? s.section("lfc") : config::Section(YAML::Node(YAML::NodeType::Map), s.file(), "lfc"));
  s.finish();
  return g;
}

GainSet GainSet::load(const std::string& name_or_path, const std::string& referring_file, const std::string& key) {
  const std::string path = config::resolve_named_file(name_or_path, folder("gains"), referring_file, key);
  return from_section(config::Section::load_file(path));
}

Scenario Scenario::load(const std::string& path) {
  Scenario sc = from_section(config::Section::load_file(path));
  return sc;
}

Scenario Scenario::from_section(const config::Section& s) {
  Scenario sc;
  sc.file = s.file();
  sc.name = s.text("name");
  if (sc.name.empty() || sc.name.find_first_of("/\\\"\n") != std::string::npos) {
    throw s.error("name", "must be a non-empty name without '/', '\\', '\"' or newlines");
  }
  sc.duration_s = s.number("duration_s", {0.1, 3600.0});
  const std::string vehicle = s.text("vehicle");
  sc.vehicle = model::VehicleParams::from_section(
      config::Section::load_file(config::resolve_named_file(vehicle, folder("vehicles"), s.file(), "vehicle")));
  sc.gains = GainSet::load(s.text("gains", "default"), s.file(), "gains");
  const config::Section ref = s.section("reference");
  sc.reference = guidance::Trajectory::from_section(ref);
  sc.initial_pos_W_m = sc.reference.sample(0.0).pos_W_m;
  if (s.has("initial")) {
    const config::Section ini = s.section("initial");
    const auto p = ini.numbers<3>("position_m", {-1000.0, 1000.0});
    sc.initial_pos_W_m = {p[0], p[1], p[2]};
    ini.finish();
  }
  if (s.has("obstacles")) {
    for (const auto& o : s.sections("obstacles")) sc.obstacles.push_back(guidance::Obstacle::from_section(o));
  }
  if (s.has("disturbance")) sc.disturbance = model::DisturbanceModel::from_section(s.section("disturbance"));
  s.finish();
  return sc;
}

}  // namespace lfc::scenario
