#include "lfc/lfcd/daemon_config.hpp"

#include <stdexcept>

namespace lfc::lfcd {

namespace {

using config::Range;
using config::Section;

rt::ThreadConfig thread_config(const Section& threads, const std::string& key, rt::RunMode required_mode,
                               bool check_mode) {
  const Section s = threads.section(key);
  rt::ThreadConfig t = rt::ThreadConfig::from_section(s);
  if (check_mode && t.mode != required_mode) {
    throw s.error("mode", std::string("must be ") + (required_mode == rt::RunMode::kEvent ? "event" : "periodic") +
                              " for this thread");
  }
  return t;
}

}  // namespace

DaemonConfig DaemonConfig::from_section(const Section& root) {
  DaemonConfig c;
  c.file = root.file();
  c.output_mode = root.choice("output_mode", {"attitude", "motors"}) == "motors" ? OutputMode::kMotors
                                                                                 : OutputMode::kAttitude;
  const std::string mission_path =
      config::resolve_named_file(root.text("mission"), "sim-scenarios", root.file(), "mission");
  const scenario::Scenario sc = scenario::Scenario::load(mission_path);
  c.mission_name = sc.name;
  c.mission_file = mission_path;
  c.mission = sc.reference;
  // mission_duration_s shortens (or lengthens) the scenario's run without another file.
  c.mission_duration_s = root.number("mission_duration_s", sc.duration_s, Range{1, 3600});
  c.vehicle_file =
      root.has("vehicle") ? config::resolve_named_file(root.text("vehicle"), "vehicles", root.file(), "vehicle")
                          : sc.vehicle_file;
  c.vehicle = root.has("vehicle") ? model::VehicleParams::load(c.vehicle_file) : sc.vehicle;
  c.gains = root.has("gains") ? scenario::GainSet::load(root.text("gains"), root.file(), "gains") : sc.gains;
  c.gains_file = c.gains.file;

  const Section threads = root.section("threads");
  c.mocap_thread = thread_config(threads, "mocap_input", rt::RunMode::kEvent, true);
  c.reference_thread = thread_config(threads, "reference_generator", rt::RunMode::kEvent, true);
  c.position_thread = thread_config(threads, "position_loop", rt::RunMode::kEvent, true);
  c.can_thread = thread_config(threads, "can_interface",
                               c.output_mode == OutputMode::kMotors ? rt::RunMode::kPeriodic : rt::RunMode::kEvent,
                               true);
  if (c.output_mode == OutputMode::kMotors && c.can_thread.period_ns > 2'500'000) {
    throw threads.section("can_interface").error("period_us", "motors mode runs the attitude loop here: at most 2500 us (400 Hz)");
  }
  c.others_cpus = rt::cpus_from_section(threads, "others_cpus");
  threads.finish();

  const Section flight_section = root.has("flight") ? root.section("flight") : Section::load_string("{}", root.file());
  c.flight = flight_config_from_section(flight_section);
  c.descent = descent_config_from_section(flight_section, c.flight, c.vehicle.mass_kg);
  c.descent.linear_drag_N_per_mps = c.vehicle.linear_drag_N_per_mps;
  // c.can holds the defaults already. Not `has ? load : CanConfig{}`: GCC 12 at -O3 reports a
  // false -Wmaybe-uninitialized on that temporary's strings when it is destroyed.
  if (root.has("can")) c.can = can_config_from_section(root.section("can"));
  // The attitude link's graded rules (lfc::flight): the FC flies attitude in attitude mode, and
  // can.ahrs_timeout_ms is where a late ahrs.Solution starts to count.
  c.flight.attitude_by_fc = c.output_mode == OutputMode::kAttitude;
  c.flight.ahrs_late_ms = c.can.ahrs_timeout_ms;
  if (c.flight.ahrs_hold_ms <= c.flight.ahrs_late_ms) {
    throw flight_section.error("ahrs_hold_ms", "must be greater than can.ahrs_timeout_ms (" +
                                                   std::to_string(static_cast<int>(c.flight.ahrs_late_ms)) + ")");
  }
  c.telemetry = root.has("telemetry") ? telemetry_config_from_section(root.section("telemetry")) : TelemetryConfig{};
  c.logging = root.has("logging") ? logging_config_from_section(root.section("logging")) : LoggingConfig{};
  if (root.has("reference")) c.reference = reference_config_from_section(root.section("reference"));
  c.dds = root.has("dds") ? dds::DdsConfig::from_section(root.section("dds")) : dds::DdsConfig::defaults();
  c.fleet = root.has("fleet") ? fleet_config_from_section(root.section("fleet"), sc) : FleetConfig{};
  // ROS 2 namespace style: a fleet vehicle's topics live under its name (the mocap topic is its
  // own key).
  if (c.fleet.enabled()) c.dds.put_under_vehicle(root, c.fleet.name);
  c.stats_file = root.text("stats_file", "");
  root.finish();
  return c;
}

DaemonConfig DaemonConfig::load(const std::string& path) { return from_section(Section::load_file(path)); }

}  // namespace lfc::lfcd
