#include "lfc/scenario/scenario.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>

namespace lfc::scenario {
GainSet GainSet::from_section(const config::Section& s) {
  GainSet g;
  g.position = control::PositionConfig::from_section(s.section("position"));
  g.attitude = control::AttitudeConfig::from_section(s.section("attitude"));
  g.lfc = guidance::LfcConfig::from_section(s.has("lfc") ? s.section("lfc") : config::Section(YAML::Node(YAML::NodeType::Map), s.file(), "lfc"));
  s.finish();
  return g;
}

GainSet GainSet::load(const std::string& name_or_path, const std::string& referring_file, const std::string& key) {
  const std::string path = config::resolve_named_file(name_or_path, "gains", referring_file, key);
  GainSet g = from_section(config::Section::load_file(path));
  g.file = path;
  return g;
}

const std::array<config::NumberKey<Sensing>, 4>& Sensing::number_keys() {
  using config::Range;
  static const std::array<config::NumberKey<Sensing>, 4> keys{{
      {"mocap_rate_hz", &Sensing::mocap_rate_hz, Range{10.0, 500.0}},
      {"mocap_latency_ms", &Sensing::mocap_latency_ms, Range{0.0, 90.0}},
      {"mocap_noise_m", &Sensing::mocap_noise_m, Range{0.0, 0.05}},
      {"mocap_jitter_ms", &Sensing::mocap_jitter_ms, Range{0.0, 50.0}},
  }};
  return keys;
}

const std::array<config::IntegerKey<Sensing>, 1>& Sensing::integer_keys() {
  static const std::array<config::IntegerKey<Sensing>, 1> keys{{
      config::integer_key<&Sensing::seed>("seed", config::Range{0, 1000000000}),
  }};
  return keys;
}

Sensing Sensing::from_section(const config::Section& s) {
  Sensing c;
  c.enabled = true;
  config::read_numbers(s, c, number_keys());
  config::read_numbers(s, c, integer_keys());
  if (c.mocap_latency_ms + c.mocap_jitter_ms > 95.0) {
    throw s.error("mocap_jitter_ms", "latency plus jitter must stay below the mocap chain's 100 ms stale limit");
  }
  s.finish();
  return c;
}

std::optional<Scenario::Unservable> Scenario::unservable() const {
  // Sampled at 20 Hz over the run: every moment an obstacle's field could reach the leader
  // (within its cut-off, plus the keep-out), the speed at which it passes the leader.
  const guidance::LfcConfig& lfc = gains.lfc;
  const double keep_out = vehicle.body_radius_m + lfc.margin_m;
  const double max_accel = 9.81 * std::tan(gains.position.max_tilt_deg * std::numbers::pi / 180.0);
  const double brake_limit = max_accel / lfc.barrier_rate_ps;  // the barrier brakes at rate x speed
  const double speed_limit = std::min(lfc.max_ref_speed_mps, brake_limit);
  for (std::size_t m = 0; m < obstacles.size(); ++m) {
    for (long k = 0; 0.05 * static_cast<double>(k) <= duration_s; ++k) {
      const double t = 0.05 * static_cast<double>(k);
      const guidance::ObstacleState o = obstacles[m].sample(t);
      const guidance::TrajectorySample l = reference.sample(t);
      const double width = o.extent_m.isZero(0.0) ? (o.zone_radius_m - o.radius_m) / lfc.zone_sigmas : o.extent_m.maxCoeff();
      if (o.clearance_m(l.pos_W_m) > lfc.cutoff_sigmas * width + keep_out) continue;
      const double v = (o.vel_W_mps - l.vel_W_mps).norm();
      if (v <= speed_limit) continue;
      char buf[320];
      if (lfc.max_ref_speed_mps <= brake_limit) {
        std::snprintf(buf, sizeof buf,
                      "passes the leader at %.2f m/s at t = %.2f s, faster than the reference may move "
                      "(lfc.max_ref_speed_mps %.2f): no zone can get the vehicle out of its way",
                      v, t, lfc.max_ref_speed_mps);
      } else {
        std::snprintf(buf, sizeof buf,
                      "passes the leader at %.2f m/s at t = %.2f s; braking for it needs lfc.barrier_rate_ps x "
                      "%.2f = %.1f m/s^2, more than the %.0f deg tilt limit gives (%.1f m/s^2)",
                      v, t, v, lfc.barrier_rate_ps * v, gains.position.max_tilt_deg, max_accel);
      }
      return Unservable{m, buf};
    }
  }
  return std::nullopt;
}

const char* to_string(FleetGraph g) noexcept {
  switch (g) {
    case FleetGraph::complete: return "complete";
    case FleetGraph::ring: return "ring";
    case FleetGraph::leader_only: return "leader_only";
  }
  return "?";
}

bool FleetSpec::edge(std::size_t i, std::size_t j) const noexcept {
  const std::size_t n = vehicles.size();
  if (i == j || i >= n || j >= n) return false;
  switch (graph) {
    case FleetGraph::complete: return true;
    case FleetGraph::ring: return (i + 1) % n == j || (j + 1) % n == i;
    case FleetGraph::leader_only: return false;
  }
  return false;
}

namespace {

FleetSpec fleet_from_section(const config::Section& s, const Scenario& sc) {
  FleetSpec f;
  const std::string graph = s.choice("graph", "complete", {"complete", "ring", "leader_only"});
  f.graph = graph == "ring" ? FleetGraph::ring : graph == "leader_only" ? FleetGraph::leader_only : FleetGraph::complete;
  const std::vector<config::Section> vs = s.sections("vehicles");
  if (vs.empty() || vs.size() > FleetSpec::kMaxFleet) {
    throw s.error("vehicles", "needs 1 to " + std::to_string(FleetSpec::kMaxFleet) + " vehicles, has " +
                                  std::to_string(vs.size()));
  }
  for (const config::Section& v : vs) {
    FleetVehicle fv;
    fv.name = v.text("name");
    if (fv.name.empty() || fv.name.find_first_of("/\\\"\n .") != std::string::npos) {
      throw v.error("name", "must be a non-empty name without '/', '\\', '\"', '.', spaces or newlines");
    }
    for (const FleetVehicle& other : f.vehicles) {
      if (other.name == fv.name) throw v.error("name", "'" + fv.name + "' names two vehicles");
    }
    const auto d = v.numbers<3>("offset_m", {-100.0, 100.0});
    fv.offset_m = {d[0], d[1], d[2]};
    fv.start_W_m = sc.reference.sample(0.0).pos_W_m + fv.offset_m;
    if (v.has("start_m")) {
      const auto p = v.numbers<3>("start_m", {-1000.0, 1000.0});
      fv.start_W_m = {p[0], p[1], p[2]};
    }
    fv.vehicle = sc.vehicle;
    fv.vehicle_file = sc.vehicle_file;
    if (v.has("vehicle")) {
      fv.vehicle_file = config::resolve_named_file(v.text("vehicle"), "vehicles", v.file(), "vehicle");
      fv.vehicle = model::VehicleParams::from_section(config::Section::load_file(fv.vehicle_file));
    }
    config::read_numbers(v, fv, FleetVehicle::number_keys());
    v.finish();
    f.vehicles.push_back(std::move(fv));
  }
  s.finish();
  return f;
}

}  // namespace

Scenario Scenario::load(const std::string& path) {
  Scenario sc = from_section(config::Section::load_file(path));
  return sc;
}

const std::array<config::NumberKey<FleetVehicle>, 1>& FleetVehicle::number_keys() {
  static const std::array<config::NumberKey<FleetVehicle>, 1> keys{{
      {"stop_s", &FleetVehicle::stop_s, config::Range{0.0, 3600.0}},
  }};
  return keys;
}

const std::array<config::NumberKey<Scenario>, 1>& Scenario::number_keys() {
  static const std::array<config::NumberKey<Scenario>, 1> keys{{
      {"duration_s", &Scenario::duration_s, config::Range{0.1, 3600.0}, config::Presence::kRequired},
  }};
  return keys;
}

Scenario Scenario::from_section(const config::Section& s) {
  Scenario sc;
  sc.file = s.file();
  sc.name = s.text("name");
  if (sc.name.empty() || sc.name.find_first_of("/\\\"\n") != std::string::npos) {
    throw s.error("name", "must be a non-empty name without '/', '\\', '\"' or newlines");
  }
  config::read_numbers(s, sc, number_keys());
  const std::string vehicle = s.text("vehicle");
  sc.vehicle_file = config::resolve_named_file(vehicle, "vehicles", s.file(), "vehicle");
  sc.vehicle = model::VehicleParams::from_section(config::Section::load_file(sc.vehicle_file));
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
  std::vector<config::Section> obstacle_sections;
  if (s.has("obstacles")) {
    obstacle_sections = s.sections("obstacles");
    for (const auto& o : obstacle_sections) sc.obstacles.push_back(guidance::Obstacle::from_section(o));
  }
  if (s.has("disturbance")) sc.disturbance = model::DisturbanceModel::from_section(s.section("disturbance"));
  if (s.has("sensing")) sc.sensing = Sensing::from_section(s.section("sensing"));
  if (s.has("fleet")) sc.fleet = fleet_from_section(s.section("fleet"), sc);
  s.finish();
  if (const auto why = sc.unservable()) {
    const config::Section& o = obstacle_sections[why->obstacle];
    throw o.error(o.has("waypoints") ? "waypoints" : "velocity_mps", why->reason);
  }
  return sc;
}

}  // namespace lfc::scenario
