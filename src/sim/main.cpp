// lfc-sim --config config/sim.yaml [--out DIR] [--obstacles array|bodies|both] [--mocap-stamps FILE]:
// the simulated vehicle and mocap system.
//
// Composition root of the simulator process: the plant (VehicleSim) in real time, its DroneCAN
// nodes on can.interface (SimBus: SocketCAN vcan0, or the DroneCAN UDP multicast bus mcast:B), the
// mocap system on DDS (PoseStamped at mocap.rate_hz with latency, noise and dropouts; the
// scenario's obstacles as an ObstacleArray, as mocap bodies (a PoseStamped per body of
// dds.obstacles.bodies, same rate, latency and noise as the vehicle's), or both:
// dds.obstacles.source, or --obstacles), fault injection from the config and from stdin (one
// command per line, see sim/config.hpp; `obstacles_start` starts the obstacles' motion when
// obstacles_clock is command), and the truth: DIR/sim_trajectory.csv and DIR/sim_summary.json
// (pretty JSON) written as it runs / at exit. --mocap-stamps FILE: at exit, one line "s NS" per
// vehicle pose published (its header stamp, CLOCK_REALTIME), as lfc-bench's own publisher writes
// them: lfc-bench's flying stage B pairs them with lfcd's CAN commands.
//
// It runs at SCHED_OTHER on purpose: on a one-CPU machine the daemon's RT threads must win.
// Exit: SIGINT/SIGTERM (status 0), bad config (2), start-up failure (1).

#include "lfc/common/cli.hpp"
#include "lfc/common/clock.hpp"
#include "lfc/common/json.hpp"
#include "lfc/dds/conversions.hpp"
#include "lfc/dds/entities.hpp"
#include "lfc/dds/security.hpp"
#include "lfc/guidance/obstacle.hpp"
#include "lfc/sim/config.hpp"
#include "lfc/can/open_transport.hpp"
#include "lfc/sim/sim_bus.hpp"
#include "lfc/sim/vehicle_sim.hpp"

#include "geometry_msgs/msg/PoseStampedPubSubTypes.h"
#include "lfc_msgs/msg/ObstacleArrayPubSubTypes.h"

#include <poll.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <memory>
#include <mutex>
#include <random>
#include <string>
#include <thread>
#include <vector>

namespace {

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop.store(true); }

void sleep_until_ns(std::int64_t t_ns) {
  timespec ts{static_cast<time_t>(t_ns / 1'000'000'000), static_cast<long>(t_ns % 1'000'000'000)};
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR && !g_stop.load()) {
  }
}

/// Faults typed on stdin, handed to the loop.
class CommandInbox {
 public:
  void push(const lfc::sim::Fault& f) {
    std::lock_guard<std::mutex> lock(m_);
    q_.push_back(f);
  }
  bool pop(lfc::sim::Fault& f) {
    std::lock_guard<std::mutex> lock(m_);
    if (q_.empty()) return false;
    f = q_.front();
    q_.pop_front();
    return true;
  }
  std::atomic<bool> clear{false};
  std::atomic<bool> obstacles_start{false};
  std::atomic<int> bodies_on{-1};  ///< bodies_off / bodies_on typed: 0 / 1; -1: nothing new

 private:
  std::mutex m_;
  std::deque<lfc::sim::Fault> q_;
};

void read_commands(CommandInbox& inbox) {
  std::string line;
  while (!g_stop.load()) {
    pollfd p{STDIN_FILENO, POLLIN, 0};
    const int r = ::poll(&p, 1, 200);
    if (r <= 0) continue;
    if (!std::getline(std::cin, line)) return;  // stdin closed: no more commands
    if (line.empty()) continue;
    if (line == "clear") {
      inbox.clear.store(true);
      std::fprintf(stderr, "lfc-sim: faults cleared\n");
      continue;
    }
    if (line == "obstacles_start") {
      inbox.obstacles_start.store(true);
      continue;
    }
    if (line == "bodies_off" || line == "bodies_on") {
      inbox.bodies_on.store(line == "bodies_on" ? 1 : 0);
      continue;
    }
    lfc::sim::Fault f;
    const std::string err = lfc::sim::fault_from_command(line, f);
    if (!err.empty()) {
      std::fprintf(stderr, "lfc-sim: command '%s' rejected: %s\n", line.c_str(), err.c_str());
      continue;
    }
    inbox.push(f);
  }
}

struct ActiveFault {
  lfc::sim::Fault f;
  double begin_s = 0.0;  // sim time
  double end_s = std::numeric_limits<double>::infinity();
  bool announced = false;
};

struct PendingPose {
  std::int64_t publish_ns = 0;
  std::int64_t capture_realtime_ns = 0;
  Eigen::Vector3d pos_W_m;
  Eigen::Quaterniond q_WB;
  std::size_t body = 0;  ///< obstacle bodies: index into the body writers
};

/// Scenario obstacle `o` as lfc carries it (the ObstacleArray's entry of id `id`): the zone's gain
/// and extent from the scenario's gains, as the generator derives its field from them.
lfc::Obstacle obstacle_of(const lfc::guidance::ObstacleState& o, std::uint32_t id, const lfc::guidance::LfcConfig& g,
                          std::int64_t stamp_ns) {
  lfc::Obstacle d;
  d.id = id;
  d.pos_W_m = lfc::arr(o.pos_W_m);
  d.vel_W_mps = lfc::arr(o.vel_W_mps);
  d.shape = o.shape == lfc::guidance::Shape::sphere ? lfc::dds::ObstacleShape::Sphere : lfc::dds::ObstacleShape::Cylinder;
  d.radius_m = o.radius_m;
  d.height_m = std::isfinite(o.half_height_m) ? 2.0 * o.half_height_m : 100.0;
  d.detection_radius_m = o.zone_radius_m;
  d.zone_gain_mps = lfc::arr(g.field_amplitude_mps);
  d.zone_extent_m = lfc::arr(Eigen::Vector3d::Constant((o.zone_radius_m - o.radius_m) / g.zone_sigmas));
  d.stamp_ns = stamp_ns;
  return d;
}

constexpr const char* kUsage =
    "usage: lfc-sim [--config FILE] [--out DIR] [--obstacles array|bodies|both] [--mocap-stamps FILE]";

int run(int argc, char** argv) {
  std::string config_path = "config/sim.yaml";
  std::string out_dir = "sim-out";
  std::string obstacles_text;
  std::string stamps_path;
  CLI::App app("the simulated vehicle and mocap system", "lfc-sim");
  lfc::cli::configure(app);
  app.add_option("--config", config_path);
  app.add_option("--out", out_dir);
  CLI::Option* obstacles_opt = app.add_option("--obstacles", obstacles_text);
  app.add_option("--mocap-stamps", stamps_path);
  const lfc::cli::Parsed parsed = lfc::cli::parse(app, argc, argv);
  if (parsed.version) return 0;
  if (parsed.help) {
    std::printf("usage: lfc-sim [--config config/sim.yaml] [--out DIR] [--obstacles array|bodies|both]\n"
                "               [--mocap-stamps FILE]\n"
                "  --obstacles  what carries the scenario's obstacles (overrides dds.obstacles.source): the\n"
                "               ObstacleArray, the mocap bodies of dds.obstacles.bodies, or both\n"
                "  --mocap-stamps FILE  at exit: \"s NS\" per vehicle pose published (header stamp,\n"
                "               CLOCK_REALTIME ns), for lfc-bench --vehicle\n"
                "stdin commands: mocap_dropout [s] | mocap_latency <ms> [s] | mocap_nan [s] | mocap_jump <m> [s]\n"
                "                silent_node <id> [s] | failed_esc <index> [s] | ahrs_pause [s]\n"
                "                mocap_rate <hz> [s] | mocap_jitter <ms> [s] | esc_errors <index> [s] | clear\n"
                "                obstacles_start (obstacles_clock: command: the obstacles start moving)\n"
                "                bodies_off | bodies_on (stop / resume the obstacle bodies' poses)\n");
    return 0;
  }
  const std::vector<std::string> extra = lfc::cli::unknown(app);
  if (parsed.error || !extra.empty()) {
    // An option without its value is an unknown argument, as it always was here.
    const std::string what = !parsed.error ? "unknown argument '" + extra.front() + "'"
                             : parsed.error->kind == lfc::cli::ArgError::Kind::kMissingValue
                                 ? "unknown argument '" + parsed.error->argument + "'"
                                 : parsed.error->message;
    std::fprintf(stderr, "lfc-sim: %s (%s)\n", what.c_str(), kUsage);
    return 2;
  }
  lfc::dds::ObstacleSource obstacles_override = lfc::dds::ObstacleSource::Both;
  if (obstacles_opt->count() > 0 && !lfc::dds::obstacle_source_from_string(obstacles_text, obstacles_override)) {
    std::fprintf(stderr, "lfc-sim: --obstacles: '%s' is not array, bodies or both (%s)\n", obstacles_text.c_str(), kUsage);
    return 2;
  }
  lfc::sim::SimConfig cfg;
  try {
    cfg = lfc::sim::SimConfig::load(config_path);
  } catch (const lfc::config::ConfigError& e) {
    std::fprintf(stderr, "lfc-sim: bad config: %s\n", e.what());
    return 2;
  }
  if (obstacles_opt->count() > 0) cfg.dds.obstacles.source = obstacles_override;
  const lfc::dds::ObstacleInputConfig& obstacle_out = cfg.dds.obstacles;
  if (obstacle_out.source == lfc::dds::ObstacleSource::Bodies && obstacle_out.bodies.empty()) {
    std::fprintf(stderr, "lfc-sim: --obstacles bodies: dds.obstacles.bodies of %s lists no body\n", config_path.c_str());
    return 2;
  }
  const bool publish_array = obstacle_out.reads_array();    // the schema is lfcd's: what it reads, we write
  const bool publish_bodies = obstacle_out.reads_bodies();
  std::filesystem::create_directories(out_dir);
  // Opened now, so a bad path is refused before the vehicle exists; written at exit.
  std::ofstream stamps_file;
  std::vector<std::int64_t> pose_stamps;
  if (!stamps_path.empty()) {
    stamps_file.open(stamps_path);
    if (!stamps_file) {
      std::fprintf(stderr, "lfc-sim: --mocap-stamps %s: cannot open for writing\n", stamps_path.c_str());
      return 2;
    }
    pose_stamps.reserve(std::size_t{1} << 20);  // 2.9 h at 100 Hz; beyond that the rest is not logged
  }

  lfc::sim::VehicleSimConfig vc;
  vc.vehicle = cfg.scenario.vehicle;
  vc.attitude = cfg.scenario.gains.attitude;
  vc.start_pos_W_m = cfg.scenario.initial_pos_W_m;
  vc.ground_z_m = cfg.ground_z_m;
  vc.esc_timeout_s = cfg.can.esc_timeout_ms * 1e-3;
  vc.setpoint_timeout_s = cfg.can.setpoint_timeout_ms * 1e-3;
  vc.offboard_loss_s = cfg.can.offboard_loss_ms * 1e-3;
  vc.failsafe_descent_mps = cfg.can.failsafe_descent_mps;
  lfc::sim::VehicleSim vehicle(vc);

  lfc::can::SocketOptions opts;
  opts.timestamps = false;
  const std::unique_ptr<lfc::can::Transport> transport = lfc::can::open_transport(cfg.can.interface, opts, cfg.can.mcast);
  lfc::sim::SimBus bus(*transport, cfg.can);

  lfc::dds::load_qos_profiles(cfg.dds.qos_file);
  lfc::dds::Participant participant(cfg.dds.domain_id, cfg.dds.qos_file, nullptr, cfg.dds.enclave);
  // dds.security.mocap open: the poses go out as a mocap driver outside the keystore sends them,
  // from a participant without security (the obstacle array stays on the secure one).
  std::unique_ptr<lfc::dds::Participant> open_participant;
  if (cfg.dds.mocap_open) open_participant = std::make_unique<lfc::dds::Participant>(cfg.dds.domain_id, cfg.dds.qos_file);
  lfc::dds::Participant& mocap_participant = open_participant ? *open_participant : participant;
  lfc::dds::Writer<geometry_msgs::msg::PoseStampedPubSubType> pose_writer(mocap_participant, cfg.dds.topics.mocap_pose,
                                                                          lfc::dds::QosClass::Stream);
  std::unique_ptr<lfc::dds::Writer<lfc_msgs::msg::ObstacleArrayPubSubType>> obstacle_writer;
  if (publish_array) {
    obstacle_writer = std::make_unique<lfc::dds::Writer<lfc_msgs::msg::ObstacleArrayPubSubType>>(
        participant, cfg.dds.topics.obstacles, lfc::dds::QosClass::Stream);
  }
  // Body b of dds.obstacles.bodies carries scenario obstacle (id - 1) (checked at load).
  std::vector<std::unique_ptr<lfc::dds::Writer<geometry_msgs::msg::PoseStampedPubSubType>>> body_writers;
  std::vector<std::size_t> body_obstacle;
  if (publish_bodies) {
    for (const auto& b : obstacle_out.bodies) {
      body_writers.push_back(std::make_unique<lfc::dds::Writer<geometry_msgs::msg::PoseStampedPubSubType>>(
          mocap_participant, b.topic, lfc::dds::QosClass::Stream));
      body_obstacle.push_back(b.shape.id - 1);
      const lfc::guidance::ObstacleState o = cfg.scenario.obstacles[b.shape.id - 1].sample(0.0);
      if (std::abs(o.radius_m - b.shape.radius_m) > 1e-9 || std::abs(o.zone_radius_m - b.shape.detection_radius_m) > 1e-9) {
        std::fprintf(stderr, "lfc-sim: warning: body %u on %s: radius_m %.3f / detection_radius_m %.3f, the scenario's "
                     "obstacle %u has %.3f / %.3f (lfcd reads the body's from its own config)\n",
                     b.shape.id, b.topic.c_str(), b.shape.radius_m, b.shape.detection_radius_m, b.shape.id, o.radius_m,
                     o.zone_radius_m);
      }
    }
  }

  std::ofstream traj(out_dir + "/sim_trajectory.csv");
  traj << "t_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,qw,qx,qy,qz,m0,m1,m2,m3,on_ground,min_clearance_m\n";

  CommandInbox inbox;
  std::thread reader([&inbox] { read_commands(inbox); });
  reader.detach();  // blocked in poll at most 200 ms; the process exits right after the loop

  std::vector<ActiveFault> faults;
  std::vector<lfc::sim::Fault> scheduled = cfg.faults;
  std::mt19937 rng(cfg.mocap.seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::deque<PendingPose> pending;
  std::deque<PendingPose> pending_bodies;
  // Their own stream: the vehicle's noise is the same with or without bodies.
  std::mt19937 body_rng(cfg.mocap.seed + 1);
  std::normal_distribution<double> body_normal(0.0, 1.0);
  std::uniform_real_distribution<double> body_uniform(0.0, 1.0);
  std::mt19937 jitter_rng(cfg.mocap.seed + 2);  // its own stream: the noise is the same with or without
  std::uniform_real_distribution<double> jitter_uniform(0.0, 1.0);
  geometry_msgs::msg::PoseStamped pose_msg;
  geometry_msgs::msg::PoseStamped body_msg;
  lfc_msgs::msg::ObstacleArray obstacle_msg;

  // I/O ticks at io_rate_hz (bus in/out, mocap capture); the plant and the onboard attitude loop
  // run physics_rate_hz / io_rate_hz substeps per tick, so a slow machine pays for few syscalls.
  const int substeps = std::max(1, static_cast<int>(std::lround(cfg.physics_rate_hz / cfg.io_rate_hz)));
  const double dt_s = 1.0 / (cfg.io_rate_hz * substeps);
  const auto tick_ns = static_cast<std::int64_t>(1e9 / cfg.io_rate_hz);
  const auto mocap_period_ns = static_cast<std::int64_t>(1e9 / cfg.mocap.rate_hz);
  const auto obstacle_period_ns = static_cast<std::int64_t>(1e9 / cfg.obstacles_rate_hz);
  const auto traj_period_ns = static_cast<std::int64_t>(1e9 / cfg.trajectory_rate_hz);
  const std::int64_t t0_ns = lfc::mono_now_ns();
  const std::int64_t t0_realtime_ns = lfc::realtime_now_ns();
  std::int64_t next_tick = t0_ns, next_mocap = t0_ns, next_obstacles = t0_ns, next_traj = t0_ns;
  double takeoff_s = -1.0;
  double min_clearance_m = std::numeric_limits<double>::infinity();
  std::uint64_t published = 0, dropped = 0, arrays_published = 0, body_poses_published = 0;
  // The obstacles' motion clock: from the start, or from the obstacles_start command.
  bool obstacles_moving = cfg.obstacles_clock == lfc::sim::ObstacleClock::kStart;
  double obstacles_t0_s = 0.0;
  bool bodies_publishing = true;
  lfc::sim::MotorSource last_source = lfc::sim::MotorSource::kNone;
  std::int64_t next_link_check_ns = t0_ns;
  std::uint64_t motor_stops_in_air = 0;
  double max_stop_height_m = 0.0;
  bool was_stopped_in_air = false;
  std::fprintf(stderr, "lfc-sim: %s on %s, mocap %s at %.0f Hz (+%.1f ms), %zu obstacle(s), %zu scheduled fault(s), %s\n",
               cfg.scenario.vehicle.name.c_str(), cfg.can.interface.c_str(), cfg.dds.topics.mocap_pose.c_str(),
               cfg.mocap.rate_hz, cfg.mocap.latency_ms, cfg.scenario.obstacles.size(), cfg.faults.size(),
               (participant.security_summary() + (cfg.dds.mocap_open ? ", mocap open (unauthenticated)" : "")).c_str());
  std::fprintf(stderr, "lfc-sim: obstacles as %s%s%s, %s\n", publish_array ? cfg.dds.topics.obstacles.c_str() : "",
               publish_array && publish_bodies ? " and " : "",
               publish_bodies ? (std::to_string(body_writers.size()) + " mocap bod" + (body_writers.size() == 1 ? "y" : "ies")).c_str() : "",
               obstacles_moving ? "moving from the start" : "resting until obstacles_start");
  for (std::size_t i = 0; i < body_writers.size(); ++i) {
    std::fprintf(stderr, "lfc-sim: obstacle %zu as mocap body %u on %s\n", body_obstacle[i] + 1,
                 obstacle_out.bodies[i].shape.id, obstacle_out.bodies[i].topic.c_str());
  }

  while (!g_stop.load()) {
    sleep_until_ns(next_tick);
    next_tick += tick_ns;
    const std::int64_t now_ns = lfc::mono_now_ns();
    if (now_ns > next_tick + 20 * tick_ns) next_tick = now_ns;  // fell far behind: do not burst
    const double t_s = static_cast<double>(now_ns - t0_ns) * 1e-9;

    // Faults: from the schedule and from stdin.
    if (takeoff_s < 0.0 && vehicle.ever_airborne()) takeoff_s = t_s;
    for (auto it = scheduled.begin(); it != scheduled.end();) {
      const double ref = it->from_takeoff ? takeoff_s : 0.0;
      if (ref >= 0.0 && t_s >= ref + it->start_s) {
        faults.push_back({*it, t_s, it->duration_s > 0 ? t_s + it->duration_s : std::numeric_limits<double>::infinity()});
        it = scheduled.erase(it);
      } else {
        ++it;
      }
    }
    lfc::sim::Fault cmd;
    while (inbox.pop(cmd)) {
      faults.push_back({cmd, t_s, cmd.duration_s > 0 ? t_s + cmd.duration_s : std::numeric_limits<double>::infinity()});
    }
    if (inbox.clear.exchange(false)) faults.clear();
    if (inbox.obstacles_start.exchange(false)) {
      if (obstacles_moving) {
        std::fprintf(stderr, "lfc-sim: t=%.2f obstacles_start: already moving\n", t_s);
      } else {
        obstacles_moving = true;
        obstacles_t0_s = t_s;
        std::fprintf(stderr, "lfc-sim: t=%.2f obstacles start moving\n", t_s);
      }
    }
    const double obstacle_t_s = obstacles_moving ? t_s - obstacles_t0_s : 0.0;
    if (const int on = inbox.bodies_on.exchange(-1); on >= 0 && (on == 1) != bodies_publishing) {
      bodies_publishing = on == 1;
      std::fprintf(stderr, "lfc-sim: t=%.2f obstacle bodies %s\n", t_s, bodies_publishing ? "publishing again" : "silent");
    }
    bool dropout = false, nan_pose = false, ahrs_paused = false;
    double extra_latency_ms = 0.0, jump_m = 0.0, jitter_ms = 0.0, rate_hz = cfg.mocap.rate_hz;
    std::array<bool, 4> esc_failed{};
    std::array<bool, 4> esc_erroring{};
    std::array<bool, 128> silent{};
    for (auto it = faults.begin(); it != faults.end();) {
      if (t_s >= it->end_s) {
        std::fprintf(stderr, "lfc-sim: t=%.2f fault %s ended\n", t_s, lfc::sim::to_string(it->f.kind));
        it = faults.erase(it);
        continue;
      }
      if (!it->announced) {
        std::fprintf(stderr, "lfc-sim: t=%.2f fault %s started\n", t_s, lfc::sim::to_string(it->f.kind));
        it->announced = true;
      }
      switch (it->f.kind) {
        case lfc::sim::FaultKind::kMocapDropout: dropout = true; break;
        case lfc::sim::FaultKind::kMocapLatency: extra_latency_ms += it->f.latency_ms; break;
        case lfc::sim::FaultKind::kMocapNan: nan_pose = true; break;
        case lfc::sim::FaultKind::kMocapJump: jump_m += it->f.jump_m; break;
        case lfc::sim::FaultKind::kSilentNode: silent[it->f.node_id] = true; break;
        case lfc::sim::FaultKind::kFailedEsc: esc_failed[it->f.esc_index] = true; break;
        case lfc::sim::FaultKind::kEscErrors: esc_erroring[it->f.esc_index] = true; break;
        case lfc::sim::FaultKind::kAhrsPause: ahrs_paused = true; break;
        case lfc::sim::FaultKind::kMocapRate: rate_hz = it->f.rate_hz; break;
        case lfc::sim::FaultKind::kMocapJitter: jitter_ms = std::max(jitter_ms, it->f.jitter_ms); break;
      }
      ++it;
    }
    for (std::size_t i = 0; i < 4; ++i) {
      vehicle.set_esc_failed(i, esc_failed[i]);
      vehicle.set_esc_erroring(i, esc_erroring[i]);
    }

    // The bus link, 10 times a second: an interface taken down, or deleted and re-created, is
    // found again (the socket is rebound) as lfcd does; the vehicle flies on meanwhile.
    if (now_ns >= next_link_check_ns) {
      next_link_check_ns = now_ns + 100'000'000;
      const lfc::can::LinkEvent e = transport->check_link();
      if (e != lfc::can::LinkEvent::none) {
        std::fprintf(stderr, "lfc-sim: t=%.2f CAN %s %s\n", t_s, cfg.can.interface.c_str(), lfc::can::to_string(e));
      }
    }
    // Bus in, plant, bus out.
    bus.receive(vehicle, t_s, now_ns);
    for (int k = 0; k < substeps; ++k) vehicle.step(t_s + k * dt_s, dt_s);
    if (vehicle.source() != last_source) {
      std::fprintf(stderr, "lfc-sim: t=%.2f motors driven by %s\n", t_s, lfc::sim::to_string(vehicle.source()));
      last_source = vehicle.source();
    }
    // Motors stopped while in the air (a kill, or a flight controller told to stop): counted with
    // the height it happened at, so a test can tell a stop in the air from one on the ground.
    const bool stopped_in_air = vehicle.motors_stopped() && !vehicle.on_ground();
    if (stopped_in_air && !was_stopped_in_air) {
      ++motor_stops_in_air;
      max_stop_height_m = std::max(max_stop_height_m, vehicle.state().pos_W_m.z() - cfg.ground_z_m);
      std::fprintf(stderr, "lfc-sim: t=%.2f motors stopped in the air at %.2f m\n", t_s,
                   vehicle.state().pos_W_m.z() - cfg.ground_z_m);
    }
    was_stopped_in_air = stopped_in_air;
    bus.pause_ahrs(ahrs_paused);
    bus.transmit(vehicle, now_ns, [&silent](std::uint8_t node) { return silent[node]; });

    const lfc::model::QuadState& s = vehicle.state();
    for (const auto& o : cfg.scenario.obstacles) {
      min_clearance_m = std::min(min_clearance_m, o.sample(obstacle_t_s).clearance_m(s.pos_W_m));
    }

    // Mocap: capture now, publish after the latency.
    if (now_ns >= next_mocap) {
      const std::int64_t period_ns = rate_hz == cfg.mocap.rate_hz ? mocap_period_ns : static_cast<std::int64_t>(1e9 / rate_hz);
      next_mocap += period_ns;
      if (now_ns > next_mocap) next_mocap = now_ns + period_ns;
      const bool lose = dropout || uniform(rng) < cfg.mocap.dropout_probability;
      if (lose) {
        ++dropped;
      } else {
        PendingPose p;
        p.capture_realtime_ns = lfc::realtime_now_ns();
        const double jitter = jitter_ms > 0.0 ? jitter_ms * jitter_uniform(jitter_rng) : 0.0;
        p.publish_ns = now_ns + static_cast<std::int64_t>((cfg.mocap.latency_ms + extra_latency_ms + jitter) * 1e6);
        // A camera system's samples come in order: one held back holds back the next.
        if (!pending.empty()) p.publish_ns = std::max(p.publish_ns, pending.back().publish_ns);
        const Eigen::Vector3d noise(normal(rng), normal(rng), normal(rng));
        p.pos_W_m = s.pos_W_m + cfg.mocap.noise_pos_m * noise + Eigen::Vector3d(jump_m, 0, 0);
        if (nan_pose) p.pos_W_m.x() = std::numeric_limits<double>::quiet_NaN();
        const Eigen::Vector3d rot(normal(rng), normal(rng), normal(rng));
        const Eigen::Vector3d rv = cfg.mocap.noise_rot_rad * rot;
        p.q_WB = (s.q_WB * Eigen::Quaterniond(Eigen::AngleAxisd(rv.norm(), rv.norm() > 0 ? rv.normalized()
                                                                                         : Eigen::Vector3d::UnitX())))
                     .normalized();
        pending.push_back(p);
      }
      // The obstacle bodies, captured with the vehicle (one mocap frame): same latency and noise,
      // their own dropouts; a mocap dropout fault silences the whole system.
      for (std::size_t b = 0; b < body_writers.size(); ++b) {
        if (!bodies_publishing || dropout || body_uniform(body_rng) < cfg.mocap.dropout_probability) continue;
        PendingPose p;
        p.capture_realtime_ns = lfc::realtime_now_ns();
        p.publish_ns = now_ns + static_cast<std::int64_t>((cfg.mocap.latency_ms + extra_latency_ms) * 1e6);
        const Eigen::Vector3d noise(body_normal(body_rng), body_normal(body_rng), body_normal(body_rng));
        p.pos_W_m = cfg.scenario.obstacles[body_obstacle[b]].sample(obstacle_t_s).pos_W_m + cfg.mocap.noise_pos_m * noise;
        p.q_WB = Eigen::Quaterniond::Identity();
        p.body = b;
        pending_bodies.push_back(p);
      }
    }
    while (!pending.empty() && pending.front().publish_ns <= now_ns) {
      const PendingPose& p = pending.front();
      lfc::dds::to_msg(p.pos_W_m, p.q_WB, p.capture_realtime_ns, cfg.dds.world_frame_id, pose_msg);
      pose_writer.write(pose_msg);
      ++published;
      if (stamps_file.is_open() && pose_stamps.size() < pose_stamps.capacity()) pose_stamps.push_back(p.capture_realtime_ns);
      pending.pop_front();
    }
    while (!pending_bodies.empty() && pending_bodies.front().publish_ns <= now_ns) {
      const PendingPose& p = pending_bodies.front();
      lfc::dds::to_msg(p.pos_W_m, p.q_WB, p.capture_realtime_ns, cfg.dds.world_frame_id, body_msg);
      body_writers[p.body]->write(body_msg);
      ++body_poses_published;
      pending_bodies.pop_front();
    }
    if (obstacle_writer && now_ns >= next_obstacles && !cfg.scenario.obstacles.empty()) {
      next_obstacles = now_ns + obstacle_period_ns;
      lfc::dds::ObstacleSet set;
      set.stamp_ns = now_ns;
      for (std::size_t i = 0; i < cfg.scenario.obstacles.size() && i < lfc::dds::kMaxObstacles; ++i) {
        set.items[set.count++] = obstacle_of(cfg.scenario.obstacles[i].sample(obstacle_t_s),
                                             static_cast<std::uint32_t>(i + 1), cfg.scenario.gains.lfc, now_ns);
      }
      lfc::dds::to_msg(set, cfg.dds.world_frame_id, obstacle_msg);
      obstacle_writer->write(obstacle_msg);
      ++arrays_published;
    }
    if (now_ns >= next_traj) {
      next_traj = now_ns + traj_period_ns;
      const auto& m = vehicle.motor_command();
      char line[512];
      std::snprintf(line, sizeof line, "%.4f,%.5f,%.5f,%.5f,%.4f,%.4f,%.4f,%.5f,%.5f,%.5f,%.5f,%.3f,%.3f,%.3f,%.3f,%d,%.4f\n",
                    t_s, s.pos_W_m.x(), s.pos_W_m.y(), s.pos_W_m.z(), s.vel_W_mps.x(), s.vel_W_mps.y(),
                    s.vel_W_mps.z(), s.q_WB.w(), s.q_WB.x(), s.q_WB.y(), s.q_WB.z(), m[0], m[1], m[2], m[3],
                    vehicle.on_ground() ? 1 : 0, min_clearance_m);
      traj << line;
    }
  }

  traj.flush();
  for (const std::int64_t t : pose_stamps) stamps_file << "s " << t << '\n';
  stamps_file.flush();
  const double body_radius = cfg.scenario.vehicle.body_radius_m;
  const bool landed = vehicle.ever_airborne() && vehicle.on_ground();
  lfc::json::Json summary = {
      {"min_clearance_m", lfc::json::number(std::isfinite(min_clearance_m) ? min_clearance_m : -1.0)},
      {"body_radius_m", lfc::json::number(body_radius)},
      {"collision", min_clearance_m < body_radius},
      {"airborne", vehicle.ever_airborne()},
      {"landed", landed},
      {"motors_stopped", vehicle.motors_stopped()},
      {"motor_stops_in_air", motor_stops_in_air},
      {"max_motor_stop_height_m", lfc::json::number(max_stop_height_m)},
      {"last_touchdown_speed_mps", lfc::json::number(vehicle.last_touchdown_speed_mps())},
      {"max_touchdown_speed_mps", lfc::json::number(vehicle.max_touchdown_speed_mps())},
      {"mocap_published", published},
      {"mocap_dropped", dropped},
      {"obstacle_source", lfc::dds::to_string(obstacle_out.source)},
      {"obstacle_arrays_published", arrays_published},
      {"obstacle_body_poses_published", body_poses_published},
      {"can_rx_attitude_setpoints", bus.stats().rx_attitude_setpoints},
      {"can_rx_raw_commands", bus.stats().rx_raw_commands},
      {"can_rx_malformed", bus.rx_stats().malformed()},
      {"can_tx_failures", bus.stats().tx_failures}};
  // sim_trajectory.csv's t_s = 0 on this host's clocks: several simulators' tracks (a fleet SIL)
  // are put on one time line with it.
  summary["t0_mono_ns"] = t0_ns;
  summary["t0_realtime_ns"] = t0_realtime_ns;
  summary["fleet_vehicle"] = cfg.fleet_vehicle;
  std::ofstream js(out_dir + "/sim_summary.json");
  js << lfc::json::dump(summary, 2);
  if (const auto* udp = dynamic_cast<const lfc::can::UdpMulticastBus*>(transport.get())) {
    std::fprintf(stderr, "lfc-sim: CAN %s\n", udp->summary().c_str());
  }
  std::fprintf(stderr, "lfc-sim: stopped; landed=%d touchdown=%.2f m/s min_clearance=%.3f m\n", landed ? 1 : 0,
               vehicle.last_touchdown_speed_mps(), min_clearance_m);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  try {
    return run(argc, argv);
  } catch (const lfc::config::ConfigError& e) {
    std::fprintf(stderr, "lfc-sim: bad config: %s\n", e.what());
    return 2;
  } catch (const lfc::dds::SecurityError& e) {
    std::fprintf(stderr, "lfc-sim: DDS Security refused: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "lfc-sim: %s\n", e.what());
    return 1;
  }
}
