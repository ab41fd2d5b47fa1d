// lfc-scenario --scenario FILE.yaml --out DIR [--no-plots]
// Runs one scenario offline (simulated time) and writes DIR/summary.json, DIR/trajectory.csv,
// DIR/obstacles.csv and, when gnuplot is installed and --no-plots is not given, the PNG plots
// of scripts/plot-scenario. A scenario with a fleet: section writes each vehicle's files to
// DIR/<vehicle name>/ and the fleet's summary (FleetSummary, with every vehicle's) to
// DIR/summary.json; its plots show every vehicle. Exit codes: 0 ran (even with a collision: read summary.json),
// 2 bad command line or scenario, 3 output could not be written.

#include "lfc/common/cli.hpp"
#include "lfc/scenario/runner.hpp"
#include "lfc/scenario/scenario.hpp"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

extern char** environ;

namespace {

constexpr const char* kUsage =
    "usage: lfc-scenario --scenario FILE.yaml --out DIR [--no-plots]\n"
    "  Runs a scenario offline and writes DIR/summary.json, DIR/trajectory.csv, DIR/obstacles.csv\n"
    "  and, when gnuplot is installed, the PNG plots (scripts/plot-scenario).\n";

int usage_error(const std::string& what) {
  std::cerr << "lfc-scenario: " << what << "\n" << kUsage;
  return 2;
}

bool write_file(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f << text;
  if (!f) std::cerr << "lfc-scenario: cannot write " << path << "\n";
  return static_cast<bool>(f);
}

bool on_path(const std::string& exe) {
  const char* path = std::getenv("PATH");
  if (path == nullptr) return false;
  std::string p(path);
  std::size_t start = 0;
  while (start <= p.size()) {
    const std::size_t end = p.find(':', start);
    const std::string dir = p.substr(start, end == std::string::npos ? std::string::npos : end - start);
    if (!dir.empty() && ::access((dir + "/" + exe).c_str(), X_OK) == 0) return true;
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return false;
}

int run_plots(const std::string& dir) {
  const std::string script = lfc::config::data_dir() + "/plot-scenario";
  if (::access(script.c_str(), X_OK) != 0 || !on_path("gnuplot")) return -1;
  std::vector<std::string> args{script, dir};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawn(&pid, script.c_str(), nullptr, nullptr, argv.data(), environ) != 0) return 1;
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return 1;
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 1;
}

}  // namespace

int main(int argc, char** argv) {
  std::string scenario_path;
  std::string out_dir;
  bool no_plots = false;
  CLI::App app("runs one scenario offline", "lfc-scenario");
  lfc::cli::configure(app);
  app.add_option("--scenario", scenario_path);
  app.add_option("--out", out_dir);
  app.add_flag("--no-plots", no_plots);
  const lfc::cli::Parsed parsed = lfc::cli::parse(app, argc, argv);
  if (parsed.version) return 0;
  if (parsed.help) {
    std::cout << kUsage;
    return 0;
  }
  if (parsed.error) {
    if (parsed.error->kind == lfc::cli::ArgError::Kind::kMissingValue) {
      return usage_error("option " + parsed.error->argument + " needs a value");
    }
    return usage_error(parsed.error->message);
  }
  if (const std::vector<std::string> extra = lfc::cli::unknown(app); !extra.empty()) {
    return usage_error("unknown argument '" + extra.front() + "'");
  }
  const bool plots = !no_plots;
  if (scenario_path.empty()) return usage_error("missing --scenario FILE.yaml");
  if (out_dir.empty()) return usage_error("missing --out DIR");

  lfc::scenario::Scenario sc;
  try {
    sc = lfc::scenario::Scenario::load(scenario_path);
  } catch (const std::exception& e) {
    std::cerr << "lfc-scenario: " << e.what() << "\n";
    return 2;
  }

  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) {
    std::cerr << "lfc-scenario: cannot create " << out_dir << ": " << ec.message() << "\n";
    return 3;
  }
  if (sc.fleet) {
    const auto& vehicles = sc.fleet->vehicles;
    std::vector<std::ofstream> files(vehicles.size());
    std::vector<std::ostream*> csvs;
    for (std::size_t i = 0; i < vehicles.size(); ++i) {
      const std::string dir = out_dir + "/" + vehicles[i].name;
      std::filesystem::create_directories(dir, ec);
      files[i].open(dir + "/trajectory.csv", std::ios::binary | std::ios::trunc);
      if (ec || !files[i]) {
        std::cerr << "lfc-scenario: cannot write " << dir << "/trajectory.csv\n";
        return 3;
      }
      csvs.push_back(&files[i]);
    }
    lfc::scenario::FleetRunner runner(sc);
    const lfc::scenario::FleetSummary fs = runner.run(csvs);
    bool ok = write_file(out_dir + "/summary.json", lfc::scenario::to_json(fs));
    for (std::size_t i = 0; i < vehicles.size(); ++i) {
      files[i].close();
      const std::string dir = out_dir + "/" + vehicles[i].name;
      ok = ok && files[i].good() && write_file(dir + "/summary.json", lfc::scenario::to_json(fs.vehicles[i])) &&
           write_file(dir + "/obstacles.csv", lfc::scenario::obstacles_csv(fs.vehicles[i]));
    }
    if (!ok) return 3;
    std::printf("%s: %zu vehicles (%s), min inter-vehicle distance %.3f m (margin over the radii %.3f m), "
                "formation rms %.4f m (in formation from %.1f s), collision %s, %.0fx real time\n",
                fs.name.c_str(), vehicles.size(), fs.graph.c_str(), fs.min_inter_vehicle_distance_m,
                fs.min_inter_vehicle_margin_m, fs.formation_rms_error_m, fs.formation_acquired_s,
                fs.collision ? "true" : "false",
                fs.realtime_factor);
    for (std::size_t i = 0; i < vehicles.size(); ++i) {
      const auto& v = fs.vehicles[i];
      std::printf("  %s: min clearance %.3f m, max deviation %.3f m, rms %.4f m, final error %.3f m\n",
                  fs.names[i].c_str(), v.min_clearance_m, v.max_deviation_m, v.rms_tracking_error_m, v.final_error_m);
    }
    std::fflush(stdout);
    if (plots) {
      const int rc = run_plots(out_dir);
      if (rc > 0) std::cerr << "lfc-scenario: warning: plot-scenario failed (exit " << rc << ")\n";
    }
    return 0;
  }
  const std::string traj_path = out_dir + "/trajectory.csv";
  std::ofstream traj(traj_path, std::ios::binary | std::ios::trunc);
  if (!traj) {
    std::cerr << "lfc-scenario: cannot write " << traj_path << "\n";
    return 3;
  }
  lfc::scenario::Runner runner(sc);
  const lfc::scenario::Summary s = runner.run(&traj);
  traj.close();
  for (const auto& [name, text] : {std::pair{std::string("summary.json"), lfc::scenario::to_json(s)},
                                  std::pair{std::string("obstacles.csv"), lfc::scenario::obstacles_csv(s)}}) {
    std::ofstream f(out_dir + "/" + name, std::ios::binary | std::ios::trunc);
    f << text;
    if (!f) {
      std::cerr << "lfc-scenario: cannot write " << out_dir << "/" << name << "\n";
      return 3;
    }
  }
  if (!traj.good() && !traj.eof()) {
    std::cerr << "lfc-scenario: writing " << traj_path << " failed\n";
    return 3;
  }
  std::printf("%s: min_clearance %.3f m (body radius %.3f), collision %s, max deviation %.3f m, rms %.4f m, "
              "recovery %.1f s, max tilt %.1f deg, swing %.4f m, %.0fx real time\n",
              s.name.c_str(), s.min_clearance_m, s.body_radius_m, s.collision ? "true" : "false", s.max_deviation_m,
              s.rms_tracking_error_m, s.recovery_time_s, s.max_tilt_deg, s.swing_m, s.realtime_factor);
  std::fflush(stdout);
  if (plots) {
    const int rc = run_plots(out_dir);
    if (rc > 0) std::cerr << "lfc-scenario: warning: plot-scenario failed (exit " << rc << ")\n";
  }
  return 0;
}
