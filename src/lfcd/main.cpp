// lfcd --config config/lfcd.yaml: the companion-computer flight daemon. The composition root:
// load the configuration, build the components, wire the buffers, start and supervise the
// threads, turn failures into an exit code. docs/architecture.md draws what is wired here.
//
//   mocap_input --MocapState--> reference_generator --ReferenceState--> position_loop
//       --AttitudeCommand--> can_interface          (each arrow a LatestValue whose Event wakes
//                                                     the next thread: event-driven chain)
//   non-RT: command I/O (commands, acks, obstacles), telemetry, the supervisor (this thread,
//   supervisor/supervisor.hpp: signals, deadline monitors, sd_notify WATCHDOG, statistics log);
//   at the end the run's statistics file (supervisor/run_stats.hpp).
//
// Exit status: 0 after SIGINT/SIGTERM (stop commands sent), 2 for a bad config or command
// line or a refused DDS Security enclave (dds.security.enclave), 1 when start-up fails (no CAN
// interface, DDS error).
//
// Benchmark options (docs/benchmarks.md), overriding the config: --can-backend memory puts the
// CAN interface on an in-process bus (can.backend; a kernel without CAN), --stage-stamps FILE
// writes per-stage stamps of every sample that drove a command (telemetry.stage_stamps_file).

#include "lfc/can/memory_bus.hpp"
#include "lfc/can/node.hpp"
#include "lfc/can/open_transport.hpp"
#include "lfc/common/cli.hpp"
#include "lfc/common/clock.hpp"
#include "lfc/dds/entities.hpp"
#include "lfc/dds/mocap_reader.hpp"
#include "lfc/dds/security.hpp"
#include "lfc/lfcd/daemon_config.hpp"
#include "lfc/lfcd/sd_notify.hpp"
#include "lfc/lfcd/shared_state.hpp"
#include "lfc/rt/alloc_guard.hpp"
#include "lfc/rt/event.hpp"
#include "lfc/rt/latest_value.hpp"
#include "lfc/rt/monitor_board.hpp"
#include "lfc/rt/thread.hpp"
#include "io/command_io.hpp"
#include "io/telemetry.hpp"
#include "logger/flight_logger.hpp"
#include "supervisor/run_stats.hpp"
#include "supervisor/supervisor.hpp"
#include "threads/can_interface/can_interface.hpp"
#include "threads/can_interface/memory_listener.hpp"
#include "threads/can_interface/stage_stamps.hpp"
#include "threads/mocap_input/mocap_input.hpp"
#include "threads/position_loop/position_loop.hpp"
#include "threads/reference_generator/reference_generator.hpp"

#include <spdlog/spdlog.h>

#include <csignal>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace lfc::lfcd {
namespace {

constexpr const char* kUsage =
    "usage: lfcd [--config config/lfcd.yaml] [--can-backend socketcan|memory] [--stage-stamps FILE]\n"
    "       lfcd --check-config FILE   (validate FILE and everything it names, say what was found where, exit)\n"
    "       lfcd --version";

// --check-config: what lfcd would load, and from which file (exit 0; a bad file exits 2 before).
void print_resolved(const std::string& path, const DaemonConfig& c) {
  std::printf("%s: valid\n", path.c_str());
  std::printf("  mission %s (%.0f s): %s\n", c.mission_name.c_str(), c.mission_duration_s, c.mission_file.c_str());
  std::printf("  vehicle %s: %s\n", c.vehicle.name.c_str(), c.vehicle_file.c_str());
  std::printf("  gains: %s\n", c.gains_file.c_str());
  std::printf("  dds.qos_file: %s (domain %d, mocap on %s)\n", c.dds.qos_file.c_str(), c.dds.domain_id,
              c.dds.topics.mocap_pose.c_str());
  if (c.fleet.enabled()) {
    std::printf("  fleet: vehicle %s of %zu (topics rt/%s/lfc/..., commands also on %s)\n", c.fleet.name.c_str(),
                c.fleet.members.size() + 1, c.fleet.name.c_str(), c.fleet.command_topic.c_str());
  }
  std::printf("  dds.security.enclave: %s\n", c.dds.enclave.empty() ? "none (DDS unauthenticated)" : c.dds.enclave.c_str());
  if (!c.dds.enclave.empty()) {
    std::printf("  dds.security.mocap: %s\n", c.dds.mocap_open ? "open (mocap and obstacle bodies unauthenticated)"
                                                               : "protected (the keystore's mocap enclave only)");
  }
  std::printf("  output %s on %s\n", to_string(c.output_mode),
              c.can.backend == CanBackend::kMemory ? "the in-memory CAN bus"
                                                   : can::parse_bus_name(c.can.interface).describe().c_str());
}

// Stack of the threads lfcd does not size itself (Fast DDS's, spdlog's): all memory is locked, so
// glibc's 8 MiB default would be resident for each of them. Measured (2026-12-22, lfc-bench
// --vehicle, lfcd flying armed without mlockall so that only touched pages are resident): the
// deepest of the 13 library threads touched 20 KiB of its stack; 256 KiB keeps 12 x that.
// 1 MiB each cost 9 MiB of VmRSS over this (docs/benchmarks.md, "lfcd's CPU and memory").
constexpr std::size_t kLibraryThreadStackBytes = 256 * 1024;

int run(int argc, char** argv) {
  if (!rt::set_default_thread_stack(kLibraryThreadStackBytes)) {
    std::fprintf(stderr, "lfcd: warning: library threads keep glibc's default stack size\n");
  }
  std::string config_path = "config/lfcd.yaml";
  std::string backend_text;
  std::string stage_stamps_text;
  std::string check_path;
  CLI::App app("lfc's companion-computer flight daemon", "lfcd");
  cli::configure(app);
  app.add_option("--config", config_path);
  CLI::Option* check_opt = app.add_option("--check-config", check_path);
  CLI::Option* backend_opt = app.add_option("--can-backend", backend_text);
  CLI::Option* stamps_opt = app.add_option("--stage-stamps", stage_stamps_text);
  const cli::Parsed parsed = cli::parse(app, argc, argv);
  if (parsed.version) return 0;
  if (parsed.help) {
    std::printf("%s\n", kUsage);
    return 0;
  }
  const std::vector<std::string> extra = cli::unknown(app);
  if (parsed.error || !extra.empty()) {
    // An option without its value is an unknown argument, as it always was here.
    const std::string what = !parsed.error ? "unknown argument '" + extra.front() + "'"
                             : parsed.error->kind == cli::ArgError::Kind::kMissingValue
                                 ? "unknown argument '" + parsed.error->argument + "'"
                                 : parsed.error->message;
    std::fprintf(stderr, "lfcd: %s (%s)\n", what.c_str(), kUsage);
    return 2;
  }
  std::optional<CanBackend> backend_override;
  if (backend_opt->count() > 0) {
    try {
      backend_override = parse_can_backend(backend_text);
    } catch (const std::invalid_argument& e) {
      std::fprintf(stderr, "lfcd: --can-backend: %s\n", e.what());
      return 2;
    }
  }
  if (check_opt->count() > 0) {
    try {
      print_resolved(check_path, DaemonConfig::load(check_path));
    } catch (const config::ConfigError& e) {
      std::fprintf(stderr, "lfcd: bad config: %s\n", e.what());
      return 2;
    }
    return 0;
  }
  std::optional<std::string> stage_stamps_override;
  if (stamps_opt->count() > 0) stage_stamps_override = stage_stamps_text;
  DaemonConfig cfg;
  try {
    cfg = DaemonConfig::load(config_path);
  } catch (const config::ConfigError& e) {
    std::fprintf(stderr, "lfcd: bad config: %s\n", e.what());
    return 2;
  }
  if (backend_override) cfg.can.backend = *backend_override;
  if (stage_stamps_override) cfg.telemetry.stage_stamps_file = *stage_stamps_override;
  const bool memory_bus_mode = cfg.can.backend == CanBackend::kMemory;
  spdlog::set_pattern("%H:%M:%S.%e lfcd %^%l%$ %v");
  spdlog::info("{}: mission {} ({} s), vehicle {}, output {} on {}, {}", config_path, cfg.mission_name,
               cfg.mission_duration_s, cfg.vehicle.name, to_string(cfg.output_mode),
               memory_bus_mode ? std::string("the in-memory CAN bus") : can::parse_bus_name(cfg.can.interface).describe(),
               cfg.dds.enclave.empty() ? std::string("DDS unauthenticated")
                                       : "DDS Security enclave " + cfg.dds.enclave +
                                             (cfg.dds.mocap_open ? ", mocap open (unauthenticated)" : ", mocap protected"));
  if (memory_bus_mode) {
    spdlog::warn("can.backend memory: CAN frames go to an in-process listener, not to a vehicle "
                 "(benchmark mode, docs/benchmarks.md)");
  }
  // threads.others_cpus, before any other thread exists: the library threads inherit it; an RT
  // thread of cpus [] gets back every CPU the process had (docs/runtime.md, "Placement").
  if (!cfg.others_cpus.empty()) {
    const std::vector<int> every = rt::confine_library_threads(cfg.others_cpus);
    for (rt::ThreadConfig* t : {&cfg.mocap_thread, &cfg.reference_thread, &cfg.position_thread, &cfg.can_thread}) {
      if (!every.empty() && t->cpus.empty()) t->cpus = every;
    }
    std::string list;
    for (const int c : cfg.others_cpus) {
      if (!list.empty()) list += ',';
      list += std::to_string(c);  // appended: GCC 12 -O3's false -Wrestrict on "," + string (bug 105329)
    }
    if (!every.empty()) spdlog::info("threads.others_cpus: the library threads run on CPUs {}", list);
  }

  // Signals are taken synchronously by the supervisor (this thread); every thread inherits the mask.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);
  SdNotifier notifier;

  // The buffers: the only state the threads share.
  rt::Event wake_reference, wake_position, wake_can;
  rt::LatestValue<MocapState> mocap(&wake_reference);
  rt::LatestValue<ReferenceState> reference(&wake_position);
  rt::LatestValue<AttitudeCommand> command(&wake_can);
  rt::LatestValue<BusHealth> bus;
  rt::LatestValue<SupervisorState> supervisor;
  rt::LatestValue<ObstacleSet> obstacles;
  rt::LatestValue<OutputOverride> output_override;
  rt::LatestValue<MissionMetrics> metrics;
  rt::LatestValue<FleetView> fleet_view;  // the other vehicles' odometry (fleet.name set)
  CommandQueue commands;
  AnswerQueue answers;
  TransitionQueue transitions;

  // Per-stage stamps for lfc-bench (off unless a file is given).
  std::unique_ptr<StageQueue> stage_queue;
  std::unique_ptr<ReceiptQueue> receipt_queue;
  std::unique_ptr<StageStampWriter> stage_writer;
  if (!cfg.telemetry.stage_stamps_file.empty()) {
    stage_writer = std::make_unique<StageStampWriter>(cfg.telemetry.stage_stamps_file);
    stage_queue = std::make_unique<StageQueue>();
    if (memory_bus_mode) receipt_queue = std::make_unique<ReceiptQueue>();
    spdlog::info("stage stamps to {}", cfg.telemetry.stage_stamps_file);
  }

  // I/O adapters.
  std::unique_ptr<can::Transport> bus_transport;
  std::unique_ptr<can::MemoryBus> memory_bus;
  std::unique_ptr<MemoryBusListener> memory_listener;
  can::Transport* transport = nullptr;
  if (memory_bus_mode) {
    memory_bus = std::make_unique<can::MemoryBus>();
    memory_listener = std::make_unique<MemoryBusListener>(memory_bus->b(), receipt_queue.get());
    transport = &memory_bus->a();
  } else {
    can::SocketOptions socket_options;
    socket_options.timestamps = false;
    bus_transport = can::open_transport(cfg.can.interface, socket_options, cfg.can.mcast);
    transport = bus_transport.get();
  }
  can::DroneCanNodeConfig node_cfg;
  node_cfg.node_id = cfg.can.node_id;
  node_cfg.command_priority = cfg.can.command_priority;
  can::DroneCanNode node(*transport, node_cfg);
  dds::load_qos_profiles(cfg.dds.qos_file);
  // The onboard log taps every endpoint made on the participant from here on.
  FlightLogger flight_logger(cfg, reference);
  dds::Participant participant(cfg.dds.domain_id, cfg.dds.qos_file, nullptr, cfg.dds.enclave);
  participant.set_tap(&flight_logger);
  // dds.security.mocap open: the poses come through a second participant without security (any
  // mocap driver on the network reaches it; commands and telemetry stay on the secure one).
  std::unique_ptr<dds::Participant> open_participant;
  if (cfg.dds.mocap_open) {
    open_participant = std::make_unique<dds::Participant>(cfg.dds.domain_id, cfg.dds.qos_file);
    open_participant->set_tap(&flight_logger);
    spdlog::warn("dds.security.mocap open: {} and the obstacle bodies are read without authentication",
                 cfg.dds.topics.mocap_pose);
  }
  dds::Participant& mocap_participant = open_participant ? *open_participant : participant;
  dds::MocapReader mocap_reader(mocap_participant, cfg.dds.topics.mocap_pose, cfg.dds.mocap);

  // The four stages and their threads.
  ReferenceGenerator generator(cfg, {mocap, bus, supervisor, obstacles, commands, answers, transitions, reference, metrics,
                                      cfg.fleet.enabled() ? &fleet_view : nullptr});
  PositionLoop position(cfg, reference, command);
  CanInterface can_if(cfg, node, command, output_override, bus, stage_queue.get());
  CommandIo command_io(participant, mocap_participant, cfg, commands, answers, obstacles, output_override, wake_can,
                       cfg.fleet.enabled() ? &fleet_view : nullptr);
  rt::RtThread can_thread(cfg.can_thread, [&can_if](rt::CycleContext& c) { can_if.cycle(c); },
                          cfg.output_mode == OutputMode::kAttitude ? &wake_can : nullptr);
  rt::RtThread position_thread(cfg.position_thread, [&position](rt::CycleContext& c) { position.cycle(c); },
                               &wake_position);
  rt::RtThread reference_thread(cfg.reference_thread, [&generator](rt::CycleContext& c) { generator.cycle(c); },
                                &wake_reference);
  MocapInputThread mocap_thread(cfg.mocap_thread, mocap_reader, mocap);
  const std::vector<rt::ThreadMonitor*> watched{&mocap_thread.monitor(), &reference_thread.monitor(),
                                                &position_thread.monitor(), &can_thread.monitor()};
  const std::vector<const rt::ThreadMonitor*> monitors(watched.begin(), watched.end());
  Telemetry telemetry(participant, cfg, {mocap, reference, command, bus, transitions, obstacles, mocap_reader, monitors});

  // Downstream first, so every stage finds its consumer running.
  if (memory_listener) memory_listener->start();
  can_thread.start();
  position_thread.start();
  reference_thread.start();
  mocap_thread.start();
  command_io.start();
  telemetry.start();
  flight_logger.start();
  const rt::RtPrivilegeReport privileges = rt::rt_privilege_report();
  spdlog::info("threads up: SCHED_FIFO {}, memory locked {}, alloc guard {}", privileges.fifo_refused ? "refused" : "ok",
               privileges.memory_locked ? "yes" : "no", rt::alloc_guard::installed() ? "installed" : "absent");
  notifier.ready();

  // The supervisor (this thread) until SIGINT/SIGTERM.
  rt::MonitorBoard board;
  for (rt::ThreadMonitor* m : watched) (void)board.add(*m);
  SupervisorConfig supervisor_cfg;
  supervisor_cfg.watchdog_period_ns = notifier.watchdog_interval_us() * 500;  // half the interval
  supervisor_cfg.stats_period_ns = static_cast<std::int64_t>(cfg.telemetry.stats_log_period_s * 1e9);
  supervisor_cfg.mocap_lost_ns = static_cast<std::int64_t>(cfg.flight.mocap_lost_ms * 1e6);
  supervisor_cfg.ahrs_timeout_ms = cfg.can.ahrs_timeout_ms;
  Supervisor supervisor_loop(supervisor_cfg,
                             {board, mocap, bus, supervisor, notifier, &can_if.latency(), stage_writer.get(),
                              stage_queue.get(), receipt_queue.get()},
                             mono_now_ns());
  (void)supervisor_loop.run(signals);

  notifier.stopping();
  command_io.set_shutdown();  // the CAN thread sends explicit stops from now on
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  rt::alloc_guard::disarm();
  mocap_thread.stop();
  reference_thread.stop();
  position_thread.stop();
  can_thread.stop();
  for (int i = 0; i < 3; ++i) can_if.send_stop();  // the CAN thread is joined: this thread owns the node now
  if (memory_listener) memory_listener->stop();
  if (stage_writer) {
    stage_writer->finish(*stage_queue, receipt_queue.get());
    spdlog::info("stage stamps: {} records, {} dropped (queue full)", stage_queue->pushed(), stage_queue->dropped());
  }
  telemetry.flush();
  telemetry.stop();
  command_io.stop();
  command_io.log_obstacle_summary();
  command_io.log_fleet_summary();
  flight_logger.stop();  // after every producer: the last mode and acks are in the file
  MissionMetrics mm;
  (void)metrics.read(mm);
  ReferenceState last;
  (void)reference.read(last);
  if (!cfg.stats_file.empty()) {
    // What the boundaries refused over the run (the CAN thread is joined: its node is ours now).
    RunStats rs;
    for (const rt::ThreadMonitor* m : monitors) rs.threads.push_back(ThreadRunStats::of(*m));
    rs.mocap_to_can_latency = can_if.latency().summary();
    rs.mission = mm;
    rs.final_state = last.state;
    rs.alloc_guard_installed = rt::alloc_guard::installed();
    rs.alloc_violations = rt::alloc_guard::counters().violations;
    const auto& mc = mocap_reader.processor().counters();
    rs.mocap = {mc.received.load(),       mc.accepted.load(),
                mc.rejected_nan.load(),   mc.rejected_jump.load(),
                mc.rejected_stale.load(), mc.rejected_out_of_order.load(),
                mc.rejected_future.load()};
    const dronecan::RxStats& rx = node.rx_stats();
    rs.can.rx_malformed = rx.malformed();
    rs.can.rx_foreign = rx.of(dronecan::RxStatus::not_extended) + rx.of(dronecan::RxStatus::service_frame) +
                        rx.of(dronecan::RxStatus::unknown_type);
    rs.can.rx_incomplete = rx.incomplete;
    rs.can.link_events = node.stats().link_events;
    rs.can.mocap_attitude_cycles = can_if.mocap_attitude_cycles();
    rs.ahrs_late_events = last.ahrs_late_events;
    rs.deadline_bursts = last.deadline_bursts;
    rs.commands_sent = can_if.commands_sent();
    rs.stop_commands_sent = can_if.stops_sent();
    rs.run_s = static_cast<double>(mono_now_ns() - supervisor_loop.start_ns()) * 1e-9;
    rs.published = participant.published_counts();
    rs.onboard_log = flight_logger.summary();
    const dds::ObstacleInput& oi = command_io.obstacles();
    rs.obstacles.source = dds::to_string(oi.config().source);
    rs.obstacles.arrays_accepted = oi.accepted_arrays();
    rs.obstacles.arrays_rejected = oi.rejected_arrays();
    for (std::size_t i = 0; i < oi.body_count(); ++i) {
      const mocap::ObstacleBody& b = oi.body(i);
      const mocap::MocapCounters& k = b.counters();
      rs.obstacles.bodies.push_back({oi.body_config(i).shape.id,
                                     oi.body_config(i).topic,
                                     {k.received.load(), k.accepted.load(), k.rejected_nan.load(), k.rejected_jump.load(),
                                      k.rejected_stale.load(), k.rejected_out_of_order.load(), k.rejected_future.load()},
                                     b.appearances(),
                                     b.drops()});
    }
    if (const NeighbourTable* nt = command_io.neighbours()) {
      json::Json members = json::Json::array();
      for (std::size_t i = 0; i < nt->size(); ++i) {
        const NeighbourCounters& k = nt->counters(i);
        members.push_back({{"name", cfg.fleet.members[i].name},
                           {"neighbour", cfg.fleet.members[i].neighbour},
                           {"received", k.received},
                           {"accepted", k.accepted},
                           {"rejected_nonfinite", k.nonfinite},
                           {"rejected_future", k.future},
                           {"rejected_out_of_order", k.out_of_order}});
      }
      const dds::CommandSubscriber& ci = command_io.command_input();
      rs.fleet = {{"name", cfg.fleet.name},
                  {"members", std::move(members)},
                  {"fleet_commands", {{"received", ci.fleet_received()},
                                      {"for_others", ci.fleet_not_addressed()},
                                      {"malformed", ci.fleet_malformed()}}},
                  {"min_neighbour_distance_m", mm.flown ? mm.min_neighbour_distance_m : -1.0},
                  {"stale_neighbour_steps", mm.stale_neighbour_steps},
                  {"unheard_neighbour_steps", mm.unheard_neighbour_steps}};
    }
    (void)write_run_stats(cfg.stats_file, rs);
  }
  if (const auto* udp = dynamic_cast<const can::UdpMulticastBus*>(transport)) {
    spdlog::info("CAN {}", udp->summary());  // the CAN thread is joined: its counters are ours
  }
  spdlog::info("stopped in state {}; {} stop commands sent", flight::to_string(last.state), can_if.stops_sent());
  return 0;
}

}  // namespace
}  // namespace lfc::lfcd

int main(int argc, char** argv) {
  try {
    return lfc::lfcd::run(argc, argv);
  } catch (const lfc::config::ConfigError& e) {
    std::fprintf(stderr, "lfcd: bad config: %s\n", e.what());
    return 2;
  } catch (const lfc::dds::SecurityError& e) {
    // Never a fallback to an unauthenticated participant: a refused enclave stops lfcd.
    std::fprintf(stderr, "lfcd: DDS Security refused: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "lfcd: start-up failed: %s\n", e.what());
    return 1;
  }
}
