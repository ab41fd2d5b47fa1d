// The issue's targets on the paper's three scenarios and the extra ones, determinism, the
// unavoidable case, scenario-file errors with their exact messages, and the command line.

#include "lfc/model/mixer.hpp"
#include "lfc/scenario/runner.hpp"
#include "lfc/scenario/scenario.hpp"

#include <gtest/gtest.h>

#include "../common/key_table.hpp"
#include "../model/error_of.hpp"
#include "source_dir.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

namespace {

using lfc::scenario::Runner;
using lfc::scenario::Scenario;
using lfc::scenario::Summary;

const std::string kRoot = LFC_SOURCE_DIR;

Summary run(const std::string& path, std::string* csv = nullptr) {
  const Scenario sc = Scenario::load(kRoot + "/" + path);
  std::ostringstream out;
  Runner runner(sc);
  Summary s = runner.run(csv != nullptr ? &out : nullptr);
  if (csv != nullptr) *csv = out.str();
  return s;
}

using lfc::test::error_of;

// The safety targets of the issue, for every scenario with an avoidable obstacle.
void expect_safe_and_back(const Summary& s) {
  EXPECT_FALSE(s.collision) << s.name;
  EXPECT_GE(s.min_clearance_m, 0.20) << s.name;
  EXPECT_GE(s.min_clearance_m, s.body_radius_m) << s.name;
  EXPECT_GE(s.zone_exit_time_s, 0.0) << s.name << ": the obstacle never reached the reference";
  EXPECT_LE(s.recovery_time_s, 10.0) << s.name;
  EXPECT_TRUE(s.recovered) << s.name;
  EXPECT_TRUE(s.finite) << s.name;
  EXPECT_EQ(s.rejected_steps, 0u) << s.name;
}

class Targets : public ::testing::TestWithParam<const char*> {};

TEST_P(Targets, NoCollisionClearanceAndBackWithin5cmIn10s) { expect_safe_and_back(run(GetParam())); }

INSTANTIATE_TEST_SUITE_P(Paper, Targets,
                         ::testing::Values("config/scenarios/hover_moving_obstacle.yaml",
                                           "config/scenarios/circle_crossing_obstacle.yaml",
                                           "config/scenarios/experiment_static_obstacle.yaml"));
INSTANTIATE_TEST_SUITE_P(Extra, Targets,
                         ::testing::Values("tests/scenario/scenarios/head_on.yaml",
                                           "tests/scenario/scenarios/parked_on_path.yaml",
                                           "tests/scenario/scenarios/two_obstacles.yaml",
                                           "tests/scenario/scenarios/fast_obstacle.yaml"));

// Issue 13's classes: safe, back, within the tilt limit and without a sustained swing.
void expect_smooth(const Summary& s) {
  EXPECT_LE(s.max_tilt_deg, 30.0) << s.name;
  EXPECT_LT(s.swing_m, 0.01) << s.name;
  EXPECT_EQ(s.overrun_steps, 0u) << s.name;
}

class Classes : public ::testing::TestWithParam<const char*> {};

TEST_P(Classes, SafeBackWithin30DegAndNoSwing) {
  const Summary s = run(GetParam());
  expect_safe_and_back(s);
  expect_smooth(s);
}

INSTANTIATE_TEST_SUITE_P(Geometry, Classes,
                         ::testing::Values("config/scenarios/converging_pair.yaml",
                                           "config/scenarios/overtaken_from_behind.yaml",
                                           "config/scenarios/lemniscate_through_column.yaml",
                                           "config/scenarios/sphere_above_path.yaml",
                                           "config/scenarios/box_below_path.yaml",
                                           "config/scenarios/second_interaction.yaml"));

// A leader that stays inside a zone: the vehicle rests outside the keep-out, still.
class StaysInZone : public ::testing::TestWithParam<const char*> {};

TEST_P(StaysInZone, RestsOutsideTheKeepOutWithoutSwinging) {
  const Summary s = run(GetParam());
  EXPECT_FALSE(s.collision) << s.name;
  EXPECT_GE(s.min_clearance_m, 0.20) << s.name;
  EXPECT_TRUE(s.finite) << s.name;
  expect_smooth(s);
}

INSTANTIATE_TEST_SUITE_P(Geometry, StaysInZone,
                         ::testing::Values("config/scenarios/hover_in_wide_zone.yaml",
                                           "config/scenarios/hover_above_table.yaml"));

// Column `name` of trajectory.csv, one value per row.
std::vector<double> csv_column(const std::string& csv, const std::string& name) {
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);
  std::size_t col = 0, k = 0;
  for (std::size_t start = 0;; ++k) {
    const std::size_t end = line.find(',', start);
    if (line.substr(start, end - start) == name) col = k;
    if (end == std::string::npos) break;
    start = end + 1;
  }
  std::vector<double> out;
  while (std::getline(in, line)) {
    std::size_t start = 0;
    for (std::size_t i = 0; i < col; ++i) start = line.find(',', start) + 1;
    out.push_back(std::stod(line.substr(start, line.find(',', start) - start)));
  }
  return out;
}

TEST(Scenario, ANarrowGapIsClosedAndTheVehicleHoldsBeforeIt) {
  std::string csv;
  const Summary s = run("config/scenarios/narrow_gap.yaml", &csv);
  EXPECT_FALSE(s.collision);
  EXPECT_GE(s.min_clearance_m, 0.20);
  expect_smooth(s);
  const std::vector<double> x = csv_column(csv, "x_m");
  ASSERT_GT(x.size(), 100u);
  double max_x = -1e9;
  for (double v : x) max_x = std::max(max_x, v);
  EXPECT_LT(max_x, 0.0) << "the vehicle went through the gate";
}

TEST(Scenario, SecondInteractionGetsAheadOfTheLeader) {
  // The paper's second interaction: the obstacle from behind makes the reference lead the
  // leader (along its direction of travel) instead of lagging it.
  std::string csv;
  (void)run("config/scenarios/second_interaction.yaml", &csv);
  const std::vector<double> lx = csv_column(csv, "ideal_x_m"), ly = csv_column(csv, "ideal_y_m");
  const std::vector<double> rx = csv_column(csv, "ref_x_m"), ry = csv_column(csv, "ref_y_m");
  double lead = 0.0, lag = 0.0;
  for (std::size_t k = 0; k < lx.size(); ++k) {
    const double angle = std::atan2(ly[k], lx[k]);  // leader on the circle, travelling CCW
    const double along = -(rx[k] - lx[k]) * std::sin(angle) + (ry[k] - ly[k]) * std::cos(angle);
    lead = std::max(lead, along);
    lag = std::min(lag, along);
  }
  EXPECT_GT(lead, 0.15);
  EXPECT_GT(lead, -lag) << "the reference fell behind more than it got ahead";
}

TEST(Scenario, CircleWithoutObstaclesTracksWithin2cmRms) {
  const Summary s = run("tests/scenario/scenarios/circle_no_obstacle.yaml");
  EXPECT_LE(s.rms_tracking_error_m, 0.02);
  EXPECT_FALSE(s.collision);
  EXPECT_EQ(s.zone_exit_time_s, -1.0);
}

TEST(Scenario, AnObstacleNoZoneCanServeIsRefusedAtLoad) {
  EXPECT_EQ(error_of([] { (void)Scenario::load(kRoot + "/tests/scenario/scenarios/unavoidable.yaml"); }),
            kRoot + "/tests/scenario/scenarios/unavoidable.yaml:8: obstacles[0].velocity_mps: passes the leader at "
                    "10.00 m/s at t = 2.90 s, faster than the reference may move (lfc.max_ref_speed_mps 3.00): no "
                    "zone can get the vehicle out of its way");
}

TEST(Scenario, UnavoidableObstacleReportsCollisionAndStaysFinite) {
  // Built in code past the load check: the runner and the chain must still report the
  // collision and stay finite.
  Scenario sc = Scenario::load(kRoot + "/config/scenarios/hover_moving_obstacle.yaml");
  lfc::guidance::ObstacleState o = sc.obstacles[0].sample(0.0);
  o.pos_W_m = {30.0, 0.0, 1.5};
  o.vel_W_mps = {-10.0, 0.0, 0.0};
  sc.obstacles = {lfc::guidance::Obstacle(o)};
  sc.duration_s = 8.0;
  ASSERT_TRUE(sc.unservable().has_value());
  Runner runner(sc);
  const Summary s = runner.run(nullptr);
  EXPECT_TRUE(s.collision);
  EXPECT_LT(s.min_clearance_m, s.body_radius_m);
  EXPECT_TRUE(s.finite);
  EXPECT_GT(s.overrun_steps, 0u);
  EXPECT_EQ(lfc::scenario::to_json(s).find("nan"), std::string::npos);
}

TEST(Scenario, SameInputGivesTheSameBytes) {
  std::string a;
  std::string b;
  const Summary sa = run("config/scenarios/hover_moving_obstacle.yaml", &a);
  const Summary sb = run("config/scenarios/hover_moving_obstacle.yaml", &b);
  EXPECT_GT(a.size(), 10000u);
  EXPECT_TRUE(a == b);
  EXPECT_EQ(lfc::scenario::to_json(sa, false), lfc::scenario::to_json(sb, false));
  EXPECT_EQ(lfc::scenario::obstacles_csv(sa), lfc::scenario::obstacles_csv(sb));
}

TEST(Scenario, SummaryHasTheIssueKeys) {
  const std::string j = lfc::scenario::to_json(run("tests/scenario/scenarios/circle_no_obstacle.yaml"));
  for (const char* k : {"\"min_clearance_m\"", "\"collision\"", "\"max_deviation_m\"", "\"rms_tracking_error_m\"",
                        "\"final_error_m\"", "\"realtime_factor\""}) {
    EXPECT_NE(j.find(k), std::string::npos) << k;
  }
}

TEST(Scenario, NanAnywhereNeverReachesTheMotors) {
  // The daemon's chain, LFC -> position -> attitude -> mixer, fed one NaN/inf input at a time:
  // the stage that sees it rejects it and holds its output, the later stages run on that held
  // value, so the motor commands stay finite and next to those of the last valid cycle.
  const Scenario sc = Scenario::load(kRoot + "/config/scenarios/hover_moving_obstacle.yaml");
  lfc::guidance::LfcGenerator lfc(sc.gains.lfc, sc.vehicle.body_radius_m);
  lfc::control::PositionController pos(sc.gains.position, sc.vehicle);
  lfc::control::AttitudeController att(sc.gains.attitude, sc.vehicle);
  lfc::model::Mixer mixer(sc.vehicle);
  lfc::model::MixerOutput mix;
  struct In {
    lfc::guidance::TrajectorySample leader;
    lfc::guidance::VehicleSample vehicle;
    lfc::guidance::ObstacleState obstacle;
    Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
    Eigen::Vector3d omega = Eigen::Vector3d::Zero();
  };
  int rejected = 0;
  auto count = [&](lfc::Status st) { rejected += st == lfc::Status::nonfinite_input ? 1 : 0; };
  auto cycle = [&](const In& in) {
    const lfc::guidance::ObstacleState obs[1] = {in.obstacle};
    count(lfc.step(in.leader, in.vehicle, obs, 0.01));
    const auto& r = lfc.output();
    count(pos.update({r.pos_W_m, r.vel_W_mps, r.acc_W_mps2, 0.0}, in.vehicle.pos_W_m, in.vehicle.vel_W_mps, 0.01));
    count(att.update(in.q, in.omega, pos.output().q_WB_desired, 0.002));
    count(mixer.mix(pos.output().thrust_N, att.torque_B_Nm(), mix));
    return mix.command;
  };
  In good;
  good.leader.pos_W_m = {0, 0, 1.5};
  good.vehicle = {{0.05, 0, 1.45}, {0.01, 0, 0}};
  good.obstacle = sc.obstacles[0].sample(15.0);
  const auto valid = cycle(good);
  ASSERT_EQ(rejected, 0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<std::function<void(In&)>> poison = {
      [&](In& i) { i.leader.pos_W_m.x() = nan; },  [&](In& i) { i.leader.vel_W_mps.y() = inf; },
      [&](In& i) { i.leader.acc_W_mps2.z() = nan; }, [&](In& i) { i.vehicle.pos_W_m.z() = nan; },
      [&](In& i) { i.vehicle.vel_W_mps.x() = -inf; }, [&](In& i) { i.obstacle.pos_W_m.y() = nan; },
      [&](In& i) { i.obstacle.radius_m = nan; },      [&](In& i) { i.q.w() = nan; },
      [&](In& i) { i.omega.x() = inf; }};
  for (std::size_t k = 0; k < poison.size(); ++k) {
    In bad = good;
    poison[k](bad);
    rejected = 0;
    const auto cmd = cycle(bad);
    EXPECT_GE(rejected, 1) << "input " << k << " was not rejected by the stage that reads it";
    for (std::size_t m = 0; m < cmd.size(); ++m) {
      EXPECT_TRUE(std::isfinite(cmd[m])) << "input " << k;
      EXPECT_NEAR(cmd[m], valid[m], 0.02) << "input " << k;
    }
  }
}

// ---- scenario file errors

const char* kGood =
    "name: t\nduration_s: 10\nvehicle: ardrone2\nreference: {type: hover, position_m: [0, 0, 1]}\n";

std::string load_error(const std::string& text) {
  return error_of([&] { (void)Scenario::from_section(lfc::config::Section::load_string(text, "bad.yaml")); });
}

TEST(ScenarioErrors, GoodTextLoads) { EXPECT_EQ(load_error(kGood), "(no error)"); }

TEST(ScenarioErrors, UnknownTopLevelKey) {
  EXPECT_EQ(load_error(std::string(kGood) + "speed: 3\n"), "bad.yaml:5: speed: unknown key");
}

TEST(ScenarioErrors, OutOfRangeDuration) {
  EXPECT_EQ(load_error("name: t\nduration_s: -5\nvehicle: ardrone2\nreference: {type: hover, position_m: [0, 0, 1]}\n"),
            "bad.yaml:2: duration_s: -5 is out of range [0.1, 3600]");
}

TEST(ScenarioErrors, UnknownVehicle) {
  const std::string e =
      load_error("name: t\nduration_s: 5\nvehicle: concorde\nreference: {type: hover, position_m: [0, 0, 1]}\n");
  EXPECT_EQ(e.rfind("bad.yaml: vehicle: 'concorde' is neither a file nor a name in vehicles (tried ", 0), 0u) << e;
  EXPECT_NE(e.find(lfc::config::data_dir() + "/vehicles/concorde.yaml"), std::string::npos) << e;
}

TEST(ScenarioErrors, ObstacleKeyTypo) {
  EXPECT_EQ(load_error(std::string(kGood) +
                       "obstacles:\n  - {position_m: [1, 0, 1], radius_m: 0.3, zone_radius_m: 0.7, colour: red}\n"),
            "bad.yaml:6: obstacles[0].colour: unknown key");
}

TEST(ScenarioErrors, ReferenceOutOfRange) {
  EXPECT_EQ(load_error("name: t\nduration_s: 5\nvehicle: ardrone2\n"
                       "reference: {type: circle, center_m: [0, 0, 1], radius_m: 1, rate_radps: 9}\n"),
            "bad.yaml:4: reference.rate_radps: 9 is out of range [-5, 5]");
}

TEST(ScenarioErrors, NanIsRejected) {
  EXPECT_EQ(load_error("name: t\nduration_s: 5\nvehicle: ardrone2\nreference: {type: hover, position_m: [0, .nan, 1]}\n"),
            "bad.yaml:4: reference.position_m[1]: '.nan' is not a finite number");
}

// ---- command line

struct Exec {
  int code;
  std::string output;
};

Exec exec(const std::string& args) {
  const std::string cmd = std::string(LFC_SCENARIO_EXE) + " " + args + " 2>&1";
  FILE* p = ::popen(cmd.c_str(), "r");
  std::string out;
  char buf[512];
  while (std::fgets(buf, sizeof buf, p) != nullptr) out += buf;
  const int st = ::pclose(p);
  return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, out};
}

TEST(Cli, BadArgumentsExitNonZeroWithAMessage) {
  Exec e = exec("--bogus");
  EXPECT_EQ(e.code, 2);
  EXPECT_EQ(e.output.rfind("lfc-scenario: unknown argument '--bogus'\nusage: lfc-scenario", 0), 0u) << e.output;
  e = exec("--scenario");
  EXPECT_EQ(e.code, 2);
  EXPECT_EQ(e.output.rfind("lfc-scenario: option --scenario needs a value\n", 0), 0u) << e.output;
  e = exec("--scenario x.yaml");
  EXPECT_EQ(e.code, 2);
  EXPECT_EQ(e.output.rfind("lfc-scenario: missing --out DIR\n", 0), 0u) << e.output;
  e = exec("--scenario /nonexistent.yaml --out /tmp/x");
  EXPECT_EQ(e.code, 2);
  EXPECT_EQ(e.output, "lfc-scenario: /nonexistent.yaml: file not found\n");
}

TEST(Cli, WritesTheOutputFiles) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("lfc_scenario_test_" + std::to_string(::getpid()));
  const Exec e = exec("--no-plots --scenario " + kRoot + "/tests/scenario/scenarios/head_on.yaml --out " + dir.string());
  EXPECT_EQ(e.code, 0) << e.output;
  for (const char* f : {"summary.json", "trajectory.csv", "obstacles.csv"}) {
    EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
  }
  std::ifstream j(dir / "summary.json");
  const std::string text((std::istreambuf_iterator<char>(j)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("\"collision\": false"), std::string::npos) << text;
  std::filesystem::remove_all(dir);
}

TEST(Cli, AnUnservableScenarioExitsWithTheReason) {
  const Exec e = exec("--no-plots --scenario " + kRoot + "/tests/scenario/scenarios/unavoidable.yaml --out /tmp/x");
  EXPECT_EQ(e.code, 2);
  EXPECT_NE(e.output.find("obstacles[0].velocity_mps: passes the leader at 10.00 m/s"), std::string::npos) << e.output;
}

// ---- a fleet (Scenario::fleet, FleetRunner)

using lfc::scenario::FleetGraph;
using lfc::scenario::FleetRunner;
using lfc::scenario::FleetSpec;
using lfc::scenario::FleetSummary;
using lfc::scenario::FleetVehicle;

FleetSummary run_fleet(const Scenario& sc, std::vector<std::string>* csvs = nullptr) {
  const std::size_t n = sc.fleet->vehicles.size();
  std::vector<std::ostringstream> outs(n);
  std::vector<std::ostream*> ptrs;
  for (auto& o : outs) ptrs.push_back(csvs != nullptr ? &o : nullptr);
  FleetRunner runner(sc);
  FleetSummary fs = runner.run(ptrs);
  if (csvs != nullptr) {
    csvs->clear();
    for (auto& o : outs) csvs->push_back(o.str());
  }
  return fs;
}

TEST(Fleet, AFleetOfOneFliesTheSingleRunBitForBit) {
  // GIVEN the paper's experiment as a single run and as a fleet of one vehicle (offset zero,
  // starting where the single run starts), THEN the trajectories are the same bytes.
  Scenario sc = Scenario::load(kRoot + "/config/scenarios/experiment_static_obstacle.yaml");
  std::string single;
  {
    std::ostringstream out;
    Runner runner(sc);
    (void)runner.run(&out);
    single = out.str();
  }
  FleetSpec spec;
  FleetVehicle v;
  v.name = "one";
  v.start_W_m = sc.initial_pos_W_m;
  v.vehicle = sc.vehicle;
  spec.vehicles.push_back(v);
  sc.fleet = spec;
  std::vector<std::string> csvs;
  const FleetSummary fs = run_fleet(sc, &csvs);
  ASSERT_EQ(csvs.size(), 1u);
  EXPECT_GT(single.size(), 10000u);
  EXPECT_TRUE(csvs[0] == single) << "the fleet of one departs from the single run";
  EXPECT_EQ(lfc::scenario::to_json(fs.vehicles[0], false), lfc::scenario::to_json(run("config/scenarios/experiment_static_obstacle.yaml"), false));
}

// The fleet goals of issue 18: no collision, every pair at least its radii plus 0.20 m apart,
// every vehicle where it belongs at the end.
void expect_fleet_safe(const FleetSummary& fs) {
  EXPECT_FALSE(fs.collision) << fs.name;
  EXPECT_GE(fs.min_inter_vehicle_margin_m, 0.20) << fs.name;
  for (std::size_t i = 0; i < fs.vehicles.size(); ++i) {
    const Summary& v = fs.vehicles[i];
    EXPECT_FALSE(v.collision) << fs.name << " " << fs.names[i];
    EXPECT_LE(v.final_error_m, 0.05) << fs.name << " " << fs.names[i];
    EXPECT_TRUE(v.finite) << fs.name << " " << fs.names[i];
    EXPECT_EQ(v.rejected_steps, 0u) << fs.name << " " << fs.names[i];
  }
}

TEST(Fleet, ATriangleOpensAroundTheExperimentsObstacleAndClosesAgain) {
  const Scenario sc = Scenario::load(kRoot + "/config/scenarios/fleet_triangle_experiment.yaml");
  const FleetSummary fs = run_fleet(sc);
  expect_fleet_safe(fs);
  EXPECT_LE(fs.formation_rms_error_m, 0.05);
  // A slot is in the obstacle's zone from the warm-up to about 88 s (the slow circle passes it):
  // the formation is judged once it has closed again, and is then within the goal.
  EXPECT_GT(fs.formation_acquired_s, Runner::kWarmup_s);
  EXPECT_LT(fs.formation_acquired_s, sc.duration_s - 10.0) << "closed again with time to keep it";
  // Every vehicle's path met the obstacle's field (the formation opened): each deviated.
  for (std::size_t i = 0; i < fs.vehicles.size(); ++i) {
    EXPECT_GE(fs.vehicles[i].zone_exit_time_s, 0.0) << fs.names[i] << ": its slot never met the zone";
    EXPECT_GT(fs.vehicles[i].max_deviation_m, 0.1) << fs.names[i];
    EXPECT_GE(fs.vehicles[i].min_clearance_m, fs.vehicles[i].body_radius_m) << fs.names[i];
  }
}

TEST(Fleet, FourVehiclesSwapToTheAntipodesByMutualAvoidanceAlone) {
  const Scenario sc = Scenario::load(kRoot + "/config/scenarios/fleet_antipodal_swap.yaml");
  ASSERT_EQ(sc.fleet->graph, FleetGraph::leader_only);
  const FleetSummary fs = run_fleet(sc);
  expect_fleet_safe(fs);
  for (const Summary& v : fs.vehicles) EXPECT_GT(v.max_deviation_m, 2.9) << "it crossed the circle";
  // They start out of formation (each at its slot's antipode): the formation is judged once it is
  // acquired, after the swap, and it is then kept within the goal.
  EXPECT_GT(fs.formation_acquired_s, 10.0) << "in formation before the swap";
  EXPECT_LT(fs.formation_acquired_s, sc.duration_s - 10.0) << "the swap left too little time in formation";
  EXPECT_LE(fs.formation_rms_error_m, 0.05);
}

TEST(Fleet, AFleetThatNeverFormsIsJudgedOnItsWholeRun) {
  Scenario sc = Scenario::load(kRoot + "/config/scenarios/fleet_antipodal_swap.yaml");
  sc.duration_s = 8.0;  // ends mid-swap, never in formation
  const FleetSummary fs = run_fleet(sc);
  EXPECT_EQ(fs.formation_acquired_s, -1.0);
  EXPECT_GT(fs.formation_rms_error_m, 0.5) << "the transit's error, not a silent 0";
}

TEST(Fleet, TheOthersPassAVehicleThatStoppedAndKeepTheirFormation) {
  const Scenario sc = Scenario::load(kRoot + "/config/scenarios/fleet_one_stops.yaml");
  const FleetSummary fs = run_fleet(sc);
  expect_fleet_safe(fs);
  EXPECT_LE(fs.formation_rms_error_m, 0.05);
  EXPECT_GT(fs.vehicles[1].max_deviation_m, 0.2) << "the middle one stepped aside for the stopped one";
}

TEST(Fleet, GraphsHaveTheirEdges) {
  FleetSpec f;
  f.vehicles.resize(4);
  f.graph = FleetGraph::complete;
  EXPECT_TRUE(f.edge(0, 3));
  EXPECT_FALSE(f.edge(2, 2));
  f.graph = FleetGraph::ring;
  EXPECT_TRUE(f.edge(0, 1));
  EXPECT_TRUE(f.edge(3, 0));
  EXPECT_FALSE(f.edge(0, 2));
  f.graph = FleetGraph::leader_only;
  EXPECT_FALSE(f.edge(0, 1));
}

TEST(ScenarioErrors, FleetSectionsAreCheckedByName) {
  const std::string base = std::string(kGood) + "fleet:\n";
  EXPECT_EQ(load_error(base + "  vehicles: [{name: a, offset_m: [0, 0, 0]}, {name: a, offset_m: [1, 0, 0]}]\n"),
            "bad.yaml:6: fleet.vehicles[1].name: 'a' names two vehicles");
  EXPECT_EQ(load_error(base + "  graph: star\n  vehicles: [{name: a, offset_m: [0, 0, 0]}]\n"),
            "bad.yaml:6: fleet.graph: 'star' is not one of: complete, ring, leader_only");
  EXPECT_EQ(load_error(base + "  vehicles: [{name: a}]\n"), "bad.yaml:6: fleet.vehicles[0].offset_m: required key is missing");
  EXPECT_EQ(load_error(base + "  vehicles: [{name: a/b, offset_m: [0, 0, 0]}]\n"),
            "bad.yaml:6: fleet.vehicles[0].name: must be a non-empty name without '/', '\\', '\"', '.', spaces or newlines");
  EXPECT_EQ(load_error(base + "  vehicles: [{name: a, offset_m: [0, 0, 0], stop_s: -1}]\n"),
            "bad.yaml:6: fleet.vehicles[0].stop_s: -1 is out of range [0, 3600]");
  EXPECT_EQ(load_error(base + "  vehicles: []\n"), "bad.yaml:6: fleet.vehicles: needs 1 to 32 vehicles, has 0");
}

using lfc::scenario::Sensing;

const char* kRest = "vehicle: ardrone2\nreference: {type: hover, position_m: [0, 0, 1]}\n";

TEST(ScenarioKeys, EveryNumberKeyIsReadIntoItsMember) {
  const lfc::test::KeyValues top = {{"duration_s", 12}};
  const lfc::test::KeyValues sensing = {
      {"mocap_rate_hz", 120}, {"mocap_latency_ms", 10}, {"mocap_noise_m", 0.002}, {"mocap_jitter_ms", 5}, {"seed", 7}};
  const lfc::test::KeyValues fleet_vehicle = {{"stop_s", 4}};
  const Scenario sc = Scenario::from_section(lfc::config::Section::load_string(
      "name: t\n" + lfc::test::yaml_lines(top) + kRest + "sensing: " + lfc::test::yaml_flow(sensing) +
          "\nfleet:\n  vehicles: [{name: a, offset_m: [0, 0, 0], stop_s: " +
          lfc::config::format_number(fleet_vehicle.at("stop_s")) + "}]\n",
      "k.yaml"));
  lfc::test::expect_members(sc, Scenario::number_keys(), top);
  EXPECT_TRUE(sc.sensing.enabled);
  lfc::test::expect_members(sc.sensing, Sensing::number_keys(), sensing);
  lfc::test::expect_members(sc.sensing, Sensing::integer_keys(), sensing);
  ASSERT_TRUE(sc.fleet.has_value());
  ASSERT_EQ(sc.fleet->vehicles.size(), 1u);
  lfc::test::expect_members(sc.fleet->vehicles[0], FleetVehicle::number_keys(), fleet_vehicle);
}

TEST(ScenarioKeys, LoadingRefusesEachTableKeyOutsideItsRange) {
  const auto load = [](const std::string& text) {
    (void)Scenario::from_section(lfc::config::Section::load_string(text, "k.yaml"));
  };
  lfc::test::expect_loading_refuses_each_key(Scenario::number_keys(), [&](const std::string& k, const std::string& v) {
    load("name: t\n" + k + ": " + v + "\n" + kRest);
  });
  const auto sensing = [&](const std::string& k, const std::string& v) {
    load(std::string(kGood) + "sensing: {" + k + ": " + v + "}\n");
  };
  lfc::test::expect_loading_refuses_each_key(Sensing::number_keys(), sensing, "sensing.");
  lfc::test::expect_loading_refuses_each_key(Sensing::integer_keys(), sensing, "sensing.");
  lfc::test::expect_loading_refuses_each_key(
      FleetVehicle::number_keys(),
      [&](const std::string& k, const std::string& v) {
        load(std::string(kGood) + "fleet:\n  vehicles: [{name: a, offset_m: [0, 0, 0], " + k + ": " + v + "}]\n");
      },
      "fleet.vehicles[0].");
}

TEST(Cli, AFleetWritesEachVehiclesFilesAndTheFleetSummary) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("lfc_fleet_test_" + std::to_string(::getpid()));
  const Exec e = exec("--no-plots --scenario " + kRoot + "/config/scenarios/fleet_antipodal_swap.yaml --out " + dir.string());
  EXPECT_EQ(e.code, 0) << e.output;
  for (const char* v : {"east", "north", "west", "south"}) {
    for (const char* f : {"summary.json", "trajectory.csv", "obstacles.csv"}) {
      EXPECT_TRUE(std::filesystem::exists(dir / v / f)) << v << "/" << f;
    }
  }
  std::ifstream j(dir / "summary.json");
  const std::string text((std::istreambuf_iterator<char>(j)), std::istreambuf_iterator<char>());
  for (const char* key : {"\"min_inter_vehicle_distance_m\"", "\"formation_rms_error_m\"", "\"formation_acquired_s\"", "\"collision\": false",
                          "\"vehicles\"", "\"name\": \"south\""}) {
    EXPECT_NE(text.find(key), std::string::npos) << key << " in " << text;
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
