#include "lfc/sim/config.hpp"

#include "lfc/can/bus_config.hpp"

#include <sstream>

namespace lfc::sim {

namespace {

using config::Range;
using config::Section;

struct KindName {
  FaultKind kind;
  const char* name;
};
constexpr KindName kKinds[] = {
    {FaultKind::kMocapDropout, "mocap_dropout"}, {FaultKind::kMocapLatency, "mocap_latency"},
    {FaultKind::kMocapNan, "mocap_nan"},         {FaultKind::kMocapJump, "mocap_jump"},
    {FaultKind::kSilentNode, "silent_node"},     {FaultKind::kFailedEsc, "failed_esc"},
    {FaultKind::kAhrsPause, "ahrs_pause"},       {FaultKind::kMocapRate, "mocap_rate"},
    {FaultKind::kMocapJitter, "mocap_jitter"},   {FaultKind::kEscErrors, "esc_errors"},
};

std::vector<std::string> kind_names() {
  std::vector<std::string> out;
  for (const auto& k : kKinds) out.emplace_back(k.name);
  return out;
}

std::uint8_t node_id(const Section& s, const std::string& key, std::int64_t fallback) {
  return static_cast<std::uint8_t>(s.integer(key, fallback, Range{1, 127}));
}

}  // namespace

const char* to_string(FaultKind k) noexcept {
  for (const auto& e : kKinds) {
    if (e.kind == k) return e.name;
  }
  return "?";
}

bool fault_kind_from_string(const std::string& s, FaultKind& out) noexcept {
  for (const auto& e : kKinds) {
    if (s == e.name) {
      out = e.kind;
      return true;
    }
  }
  return false;
}

const std::array<config::NumberKey<Fault>, 2>& Fault::number_keys() {
  static const std::array<config::NumberKey<Fault>, 2> keys{{
      {"start_s", &Fault::start_s, Range{0, 86400}},
      {"duration_s", &Fault::duration_s, Range{0, 86400}},
  }};
  return keys;
}

const std::array<config::NumberKey<Fault>, 4>& Fault::argument_keys() {
  constexpr auto kRequired = config::Presence::kRequired;
  static const std::array<config::NumberKey<Fault>, 4> keys{{
      {"latency_ms", &Fault::latency_ms, Range{0, 2000}, kRequired},
      {"jump_m", &Fault::jump_m, Range{-100, 100}, kRequired},
      {"rate_hz", &Fault::rate_hz, Range{1, 1000}, kRequired},
      {"jitter_ms", &Fault::jitter_ms, Range{0, 2000}, kRequired},
  }};
  return keys;
}

const std::array<config::IntegerKey<Fault>, 2>& Fault::integer_argument_keys() {
  constexpr auto kRequired = config::Presence::kRequired;
  static const std::array<config::IntegerKey<Fault>, 2> keys{{
      config::integer_key<&Fault::node_id>("node_id", Range{1, 127}, 1.0, kRequired),
      config::integer_key<&Fault::esc_index>("esc_index", Range{0, 3}, 1.0, kRequired),
  }};
  return keys;
}

namespace {

/// The argument of a fault kind: its key in Fault's argument tables and its name on the command
/// line.
struct KindArgument {
  FaultKind kind;
  const char* key;
  const char* noun;  // "ESC index must be 0..3"
  const char* unit;
};
constexpr KindArgument kArguments[] = {
    {FaultKind::kSilentNode, "node_id", "node ID", ""},  {FaultKind::kFailedEsc, "esc_index", "ESC index", ""},
    {FaultKind::kEscErrors, "esc_index", "ESC index", ""}, {FaultKind::kMocapLatency, "latency_ms", "latency", " ms"},
    {FaultKind::kMocapJump, "jump_m", "jump", " m"},     {FaultKind::kMocapRate, "rate_hz", "rate", " Hz"},
    {FaultKind::kMocapJitter, "jitter_ms", "jitter", " ms"},
};

const KindArgument* argument_of(FaultKind kind) {
  for (const auto& a : kArguments) {
    if (a.kind == kind) return &a;
  }
  return nullptr;
}

}  // namespace

Fault fault_from_section(const Section& s) {
  Fault f;
  fault_kind_from_string(s.choice("kind", kind_names()), f.kind);
  config::read_numbers(s, f, Fault::number_keys());
  f.from_takeoff = s.choice("from", "start", {"start", "takeoff"}) == "takeoff";
  if (const KindArgument* a = argument_of(f.kind)) {
    if (const auto* k = config::find_key(Fault::argument_keys(), a->key)) config::read_key(s, f, *k);
    if (const auto* k = config::find_key(Fault::integer_argument_keys(), a->key)) config::read_key(s, f, *k);
  }
  s.finish();
  return f;
}

std::string fault_from_command(const std::string& line, Fault& out) {
  std::istringstream in(line);
  std::string word;
  in >> word;
  Fault f;
  if (!fault_kind_from_string(word, f.kind)) return "unknown fault '" + word + "'";
  if (const KindArgument* a = argument_of(f.kind)) {
    double arg = 0.0;
    if (!(in >> arg)) return word + ": missing argument";
    const auto* n = config::find_key(Fault::argument_keys(), a->key);
    const auto* i = config::find_key(Fault::integer_argument_keys(), a->key);
    const config::Range& range = n != nullptr ? n->range : i->range;
    if (!range.contains(arg)) {
      return word + ": " + a->noun + " must be " + config::format_number(range.min) + ".." +
             config::format_number(range.max) + a->unit;
    }
    if (n != nullptr) f.*n->field = arg;
    if (i != nullptr) i->set(f, static_cast<std::int64_t>(arg));
  }
  double duration = 0.0;
  if (in >> duration) {
    if (duration < 0) return word + ": duration must be >= 0";
    f.duration_s = duration;
  }
  std::string extra;
  if (in >> extra) return word + ": unexpected '" + extra + "'";
  out = f;
  return "";
}

const std::array<config::NumberKey<MocapSimConfig>, 5>& MocapSimConfig::number_keys() {
  static const std::array<config::NumberKey<MocapSimConfig>, 5> keys{{
      {"rate_hz", &MocapSimConfig::rate_hz, Range{1, 1000}},
      {"latency_ms", &MocapSimConfig::latency_ms, Range{0, 2000}},
      {"noise_pos_m", &MocapSimConfig::noise_pos_m, Range{0, 1}},
      {"noise_rot_rad", &MocapSimConfig::noise_rot_rad, Range{0, 1}},
      {"dropout_probability", &MocapSimConfig::dropout_probability, Range{0, 1}},
  }};
  return keys;
}

const std::array<config::IntegerKey<MocapSimConfig>, 1>& MocapSimConfig::integer_keys() {
  static const std::array<config::IntegerKey<MocapSimConfig>, 1> keys{{
      config::integer_key<&MocapSimConfig::seed>("seed", Range{0, 4294967295.0}),
  }};
  return keys;
}

const std::array<config::NumberKey<CanSimConfig>, 6>& CanSimConfig::number_keys() {
  static const std::array<config::NumberKey<CanSimConfig>, 6> keys{{
      {"ahrs_rate_hz", &CanSimConfig::ahrs_rate_hz, Range{1, 1000}},
      {"esc_status_rate_hz", &CanSimConfig::esc_status_rate_hz, Range{0.1, 100}},
      {"esc_timeout_ms", &CanSimConfig::esc_timeout_ms, Range{10, 5000}},
      {"setpoint_timeout_ms", &CanSimConfig::setpoint_timeout_ms, Range{10, 5000}},
      {"offboard_loss_ms", &CanSimConfig::offboard_loss_ms, Range{10, 60000}},
      {"failsafe_descent_mps", &CanSimConfig::failsafe_descent_mps, Range{0.05, 3}},
  }};
  return keys;
}

const std::array<config::NumberKey<SimConfig>, 5>& SimConfig::number_keys() {
  static const std::array<config::NumberKey<SimConfig>, 5> keys{{
      {"ground_z_m", &SimConfig::ground_z_m, Range{-10, 10}},
      {"physics_rate_hz", &SimConfig::physics_rate_hz, Range{100, 2000}},
      {"io_rate_hz", &SimConfig::io_rate_hz, Range{50, 2000}},
      {"obstacles_rate_hz", &SimConfig::obstacles_rate_hz, Range{0.1, 100}},
      {"trajectory_rate_hz", &SimConfig::trajectory_rate_hz, Range{1, 500}},
  }};
  return keys;
}

SimConfig SimConfig::from_section(const Section& root) {
  SimConfig c;
  c.file = root.file();
  const std::string scenario_path =
      config::resolve_named_file(root.text("scenario"), "sim-scenarios", root.file(), "scenario");
  c.scenario = scenario::Scenario::load(scenario_path);
  // One vehicle of a fleet scenario (a fleet SIL runs one lfc-sim per vehicle): it starts at
  // that vehicle's start_m (default its slot at t = 0, L(0) + d_i) and, unless the vehicle entry
  // names its own, flies the scenario's vehicle.
  c.fleet_vehicle = root.text("fleet_vehicle", "");
  if (!c.fleet_vehicle.empty()) {
    const scenario::FleetVehicle* v = nullptr;
    std::string names;
    if (c.scenario.fleet) {
      for (const scenario::FleetVehicle& f : c.scenario.fleet->vehicles) {
        if (f.name == c.fleet_vehicle) v = &f;
        names += (names.empty() ? "" : ", ") + f.name;
      }
    }
    if (v == nullptr) {
      throw root.error("fleet_vehicle", "'" + c.fleet_vehicle + "' is not a vehicle of scenario " + c.scenario.name +
                                            (names.empty() ? std::string(" (it has no fleet: section)") : " (" + names + ")"));
    }
    c.scenario.initial_pos_W_m = v->start_W_m;
    c.scenario.vehicle = v->vehicle;
  }
  config::read_numbers(root, c, number_keys());
  if (c.io_rate_hz > c.physics_rate_hz) throw root.error("io_rate_hz", "must not exceed physics_rate_hz");
  c.obstacles_clock = root.choice("obstacles_clock", "start", {"start", "command"}) == "command" ? ObstacleClock::kCommand
                                                                                              : ObstacleClock::kStart;
  if (root.has("mocap")) {
    const Section m = root.section("mocap");
    config::read_numbers(m, c.mocap, MocapSimConfig::number_keys());
    config::read_numbers(m, c.mocap, MocapSimConfig::integer_keys());
    m.finish();
  }
  if (root.has("can")) {
    const Section s = root.section("can");
    const can::BusConfig bus = can::bus_config_from_section(s, {c.can.interface, c.can.mcast});
    c.can.interface = bus.interface;
    c.can.mcast = bus.mcast;
    c.can.fc_node_id = node_id(s, "fc_node_id", c.can.fc_node_id);
    if (s.has("esc_node_ids")) {
      const auto ids = s.number_list("esc_node_ids", 4, Range{1, 127});
      for (std::size_t i = 0; i < 4; ++i) c.can.esc_node_ids[i] = static_cast<std::uint8_t>(ids[i]);
    }
    config::read_numbers(s, c.can, CanSimConfig::number_keys());
    if (c.can.offboard_loss_ms < c.can.setpoint_timeout_ms) {
      throw s.error("offboard_loss_ms", "must be >= setpoint_timeout_ms (" + std::to_string(c.can.setpoint_timeout_ms) + ")");
    }
    s.finish();
  }
  c.dds = root.has("dds") ? dds::DdsConfig::from_section(root.section("dds")) : dds::DdsConfig::defaults();
  // A body publishes the scenario obstacle of its id (1-based, the ids of the ObstacleArray).
  const std::size_t n_obstacles = c.scenario.obstacles.size();
  for (std::size_t i = 0; i < c.dds.obstacles.bodies.size(); ++i) {
    const std::uint32_t id = c.dds.obstacles.bodies[i].shape.id;
    if (id < 1 || id > n_obstacles) {
      throw root.section("dds").section("obstacles").sections("bodies")[i].error(
          "id", std::to_string(id) + " names no obstacle of scenario " + c.scenario.name + " (its " +
                    std::to_string(n_obstacles) + " obstacle(s) are ids 1.." + std::to_string(n_obstacles) +
                    ", in file order)");
    }
  }
  if (root.has("faults")) {
    for (const auto& f : root.sections("faults")) c.faults.push_back(fault_from_section(f));
  }
  root.finish();
  return c;
}

SimConfig SimConfig::load(const std::string& path) { return from_section(Section::load_file(path)); }

}  // namespace lfc::sim
