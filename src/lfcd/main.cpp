// lfcd --config config/lfcd.yaml: the companion-computer flight daemon. The composition root:
// load the configuration, build the components, wire the buffers, start and supervise the
// threads, turn failures into an exit code. docs/architecture.md draws what is wired here.
//
//   mocap_input --MocapState--> reference_generator --ReferenceState--> position_loop
//       --AttitudeCommand--> can_interface          (each arrow a LatestValue whose Event wakes
//                                                     the next thread: event-driven chain)
//   non-RT: command I/O (commands, acks, obstacles), telemetry, the supervisor (this thread:
//   signals, deadline monitors, sd_notify READY/WATCHDOG, statistics).
//
// Exit status: 0 after SIGINT/SIGTERM (stop commands sent), 2 for a bad config or command
// line, 1 when start-up fails (no CAN interface, DDS error).
//
// Benchmark options (docs/benchmarks.md), overriding the config: --can-backend memory puts the
// CAN interface on an in-process bus (can.backend; a kernel without CAN), --stage-stamps FILE
// writes per-stage stamps of every sample that drove a command (telemetry.stage_stamps_file).

#include "lfc/can/memory_bus.hpp"
#include "lfc/can/node.hpp"
#include "lfc/common/clock.hpp"
#include "lfc/dds/entities.hpp"
#include "lfc/dds/mocap_reader.hpp"
#include "lfc/lfcd/daemon_config.hpp"
#include "lfc/lfcd/link_watch.hpp"
#include "lfc/lfcd/sd_notify.hpp"
#include "lfc/lfcd/shared_state.hpp"
#include "lfc/rt/alloc_guard.hpp"
#include "lfc/rt/event.hpp"
#include "lfc/rt/latest_value.hpp"
#include "lfc/rt/thread.hpp"
#include "io/command_io.hpp"
#include "io/telemetry.hpp"
#include "threads/can_interface/can_interface.hpp"
#include "threads/can_interface/memory_listener.hpp"
#include "threads/can_interface/stage_stamps.hpp"
#include "threads/mocap_input/mocap_input.hpp"
#include "threads/position_loop/position_loop.hpp"
#include "threads/reference_generator/reference_generator.hpp"

#include <spdlog/spdlog.h>

#include <cerrno>
#include <csignal>
#include <ctime>
#include <cstdio>
#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace lfc::lfcd {
namespace {

void write_stats(const std::string& path, const std::vector<const rt::ThreadMonitor*>& monitors,
                 const CanInterface& can_if, const MissionMetrics& mission, flight::State final_state,
                 const std::string& inputs_json, std::int64_t run_ns) {
  std::ofstream js(path);
  if (!js) {
    spdlog::error("stats_file: cannot write '{}'", path);
    return;
  }
  std::uint64_t misses = 0;
  js << "{\n  \"threads\": [\n";
  for (std::size_t i = 0; i < monitors.size(); ++i) {
    const rt::ThreadStats s = monitors[i]->snapshot();
    misses += s.missed_deadlines;
    js << "    {\"name\": \"" << monitors[i]->config().name << "\", \"period_us\": "
       << monitors[i]->config().period_ns / 1000 << ", \"deadline_us\": " << monitors[i]->config().deadline_ns / 1000
       << ", \"cycles\": " << s.cycles << ", \"deadline_misses\": " << s.missed_deadlines
       << ", \"overruns\": " << s.overruns << ", \"wake_latency_p99_us\": " << s.wake_latency.p99_ns / 1000
       << ", \"wake_latency_max_us\": " << s.wake_latency.max_ns / 1000
       << ", \"exec_time_p99_us\": " << s.exec_time.p99_ns / 1000
       << ", \"exec_time_max_us\": " << s.exec_time.max_ns / 1000 << "}" << (i + 1 < monitors.size() ? "," : "")
       << "\n";
  }
  const rt::HistogramSummary lat = can_if.latency().summary();
  const auto counters = rt::alloc_guard::counters();
  js << "  ],\n  \"deadline_misses\": " << misses << ",\n  \"mocap_to_can_latency_us\": {\"p50\": "
     << static_cast<double>(lat.p50_ns) / 1e3 << ", \"p99\": " << static_cast<double>(lat.p99_ns) / 1e3
     << ", \"max\": " << static_cast<double>(lat.max_ns) / 1e3 << ", \"mean\": " << static_cast<double>(lat.mean_ns) / 1e3
     << ", \"count\": " << lat.count << "},\n  \"mission\": {\"flown\": " << (mission.flown ? "true" : "false")
     << ", \"duration_s\": " << mission.duration_s << ", \"max_deviation_m\": " << mission.max_deviation_m
     << ", \"rms_tracking_error_m\": " << mission.rms_tracking_error_m
     << ", \"final_error_m\": " << mission.final_error_m
     << ", \"min_clearance_m\": " << (mission.flown ? mission.min_clearance_m : -1.0) << "},\n"
     << "  \"final_state\": \"" << flight::to_string(final_state) << "\",\n"
     << "  \"alloc_guard\": {\"installed\": " << (rt::alloc_guard::installed() ? "true" : "false")
     << ", \"violations\": " << counters.violations << "},\n"
     << inputs_json << "  \"commands_sent\": " << can_if.commands_sent() << ",\n  \"stop_commands_sent\": " << can_if.stops_sent()
     << ",\n  \"run_s\": " << static_cast<double>(run_ns) * 1e-9 << "\n}\n";
}

constexpr const char* kUsage =
    "usage: lfcd [--config config/lfcd.yaml] [--can-backend socketcan|memory] [--stage-stamps FILE]";

// Stack of the threads lfcd does not size itself (Fast DDS's, spdlog's): all memory is locked, so
// glibc's 8 MiB default would be resident for each of them.
constexpr std::size_t kLibraryThreadStackBytes = 1024 * 1024;

int run(int argc, char** argv) {
  if (!rt::set_default_thread_stack(kLibraryThreadStackBytes)) {
    std::fprintf(stderr, "lfcd: warning: library threads keep glibc's default stack size\n");
  }
  std::string config_path = "config/lfcd.yaml";
  std::optional<CanBackend> backend_override;
  std::optional<std::string> stage_stamps_override;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--config" && i + 1 < argc) {
      config_path = argv[++i];
    } else if (a == "--can-backend" && i + 1 < argc) {
      try {
        backend_override = parse_can_backend(argv[++i]);
      } catch (const std::invalid_argument& e) {
        std::fprintf(stderr, "lfcd: --can-backend: %s\n", e.what());
        return 2;
      }
    } else if (a == "--stage-stamps" && i + 1 < argc) {
      stage_stamps_override = argv[++i];
    } else if (a == "-h" || a == "--help") {
      std::printf("%s\n", kUsage);
      return 0;
    } else {
      std::fprintf(stderr, "lfcd: unknown argument '%s' (%s)\n", a.c_str(), kUsage);
      return 2;
    }
  }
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
  spdlog::info("{}: mission {} ({} s), vehicle {}, output {} on {}", config_path, cfg.mission_name,
               cfg.mission_duration_s, cfg.vehicle.name, to_string(cfg.output_mode),
               memory_bus_mode ? std::string("the in-memory CAN bus") : cfg.can.interface);
  if (memory_bus_mode) {
    spdlog::warn("can.backend memory: CAN frames go to an in-process listener, not to a vehicle "
                 "(benchmark mode, docs/benchmarks.md)");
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
  rt::LatestValue<ObstacleBuffer> obstacles;
  rt::LatestValue<OutputOverride> output_override;
  rt::LatestValue<MissionMetrics> metrics;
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
  std::unique_ptr<can::Socket> socket;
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
    socket = std::make_unique<can::Socket>(cfg.can.interface, socket_options);
    transport = socket.get();
  }
  can::DroneCanNodeConfig node_cfg;
  node_cfg.node_id = cfg.can.node_id;
  node_cfg.command_priority = cfg.can.command_priority;
  can::DroneCanNode node(*transport, node_cfg);
  dds::load_qos_profiles(cfg.dds.qos_file);
  dds::Participant participant(cfg.dds.domain_id, cfg.dds.qos_file);
  dds::MocapReader mocap_reader(participant, cfg.dds.topics.mocap_pose, cfg.dds.mocap);

  // The four stages and their threads.
  ReferenceGenerator generator(cfg, {mocap, bus, supervisor, obstacles, commands, answers, transitions, reference, metrics});
  PositionLoop position(cfg, reference, command);
  CanInterface can_if(cfg, node, command, output_override, bus, stage_queue.get());
  CommandIo command_io(participant, cfg, commands, answers, obstacles, output_override, wake_can);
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
  const rt::RtPrivilegeReport privileges = rt::rt_privilege_report();
  spdlog::info("threads up: SCHED_FIFO {}, memory locked {}, alloc guard {}", privileges.fifo_refused ? "refused" : "ok",
               privileges.memory_locked ? "yes" : "no", rt::alloc_guard::installed() ? "installed" : "absent");
  notifier.ready();

  const std::int64_t start_ns = mono_now_ns();
  const std::int64_t watchdog_period_ns = notifier.watchdog_interval_us() * 500;  // half the interval
  std::int64_t next_watchdog = start_ns, next_stats = start_ns + static_cast<std::int64_t>(cfg.telemetry.stats_log_period_s * 1e9);
  bool guard_armed = false;
  LinkWatch links(static_cast<std::int64_t>(cfg.flight.mocap_lost_ms * 1e6), cfg.can.ahrs_timeout_ms);
  MocapState link_mocap;
  BusHealth link_bus;
  std::vector<LinkEvent> link_events;
  const timespec no_wait{0, 0};
  std::int64_t next_tick = start_ns;
  for (;;) {
    // A fixed 10 Hz tick, then a non-blocking look for SIGINT/SIGTERM (a blocking sigtimedwait
    // returned at once on an earlier test kernel, user-mode Linux, and made this loop spin).
    next_tick += 100'000'000;
    const timespec until{static_cast<time_t>(next_tick / 1'000'000'000), static_cast<long>(next_tick % 1'000'000'000)};
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &until, nullptr) == EINTR) {
    }
    siginfo_t info;
    const int sig = sigtimedwait(&signals, &info, &no_wait);
    if (sig == SIGINT || sig == SIGTERM) {
      spdlog::info("signal {}: stopping (explicit stop commands first)", sig == SIGINT ? "SIGINT" : "SIGTERM");
      break;
    }
    const std::int64_t now = mono_now_ns();
    SupervisorState s;
    bool stalled = false;
    for (rt::ThreadMonitor* m : watched) {
      s.faults |= m->check();
      stalled = stalled || m->has(rt::Fault::kStalled);
      s.deadline_misses += m->snapshot().missed_deadlines;
    }
    supervisor.write(s);
    // Links to the vehicle as they come and go (also while DISARMED, when no failsafe speaks).
    (void)mocap.read(link_mocap);
    (void)bus.read(link_bus);
    link_events.clear();
    links.update(now, link_mocap, link_bus, link_events);
    for (const LinkEvent& e : link_events) {
      if (e.warning) {
        spdlog::warn("{}", e.text);
      } else {
        spdlog::info("{}", e.text);
      }
    }
    if (stage_writer) (void)stage_writer->drain(*stage_queue, receipt_queue.get());
    // After a settling second every RT loop must run without touching the heap.
    if (!guard_armed && now - start_ns > 1'000'000'000) {
      rt::alloc_guard::arm();
      guard_armed = true;
    }
    if (watchdog_period_ns > 0 && now >= next_watchdog && !stalled) {
      notifier.watchdog();  // withheld while a thread is stalled: systemd restarts us
      next_watchdog = now + watchdog_period_ns;
    }
    if (now >= next_stats) {
      next_stats = now + static_cast<std::int64_t>(cfg.telemetry.stats_log_period_s * 1e9);
      for (const rt::ThreadMonitor* m : monitors) spdlog::info("{}", m->format());
      const auto lat = can_if.latency().summary();
      spdlog::info("mocap->CAN latency p50/p99/max = {}/{}/{} us over {} commands; alloc violations {}",
                   lat.p50_ns / 1000, lat.p99_ns / 1000, lat.max_ns / 1000, lat.count,
                   rt::alloc_guard::counters().violations);
    }
  }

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
  MissionMetrics mm;
  (void)metrics.read(mm);
  ReferenceState last;
  (void)reference.read(last);
  if (!cfg.stats_file.empty()) {
    // What the boundaries refused over the run (the CAN thread is joined: its node is ours now).
    const auto& mc = mocap_reader.processor().counters();
    const dronecan::RxStats& rx = node.rx_stats();
    const std::uint32_t foreign = rx.of(dronecan::RxStatus::not_extended) + rx.of(dronecan::RxStatus::service_frame) +
                                  rx.of(dronecan::RxStatus::unknown_type);
    const std::string inputs =
        "  \"mocap\": {\"received\": " + std::to_string(mc.received.load()) +
        ", \"accepted\": " + std::to_string(mc.accepted.load()) +
        ", \"rejected_nan\": " + std::to_string(mc.rejected_nan.load()) +
        ", \"rejected_jump\": " + std::to_string(mc.rejected_jump.load()) +
        ", \"rejected_stale\": " + std::to_string(mc.rejected_stale.load()) +
        ", \"rejected_out_of_order\": " + std::to_string(mc.rejected_out_of_order.load()) +
        ", \"rejected_future\": " + std::to_string(mc.rejected_future.load()) + "},\n" +
        "  \"can\": {\"rx_malformed\": " + std::to_string(rx.malformed()) + ", \"rx_foreign\": " +
        std::to_string(foreign) + ", \"rx_incomplete\": " + std::to_string(rx.incomplete) + "},\n";
    const std::string with_ahrs =
        inputs + "  \"ahrs_late_events\": " + std::to_string(last.ahrs_late_events) + ",\n" +
        "  \"deadline_bursts\": " + std::to_string(last.deadline_bursts) + ",\n";
    write_stats(cfg.stats_file, monitors, can_if, mm, last.state, with_ahrs, mono_now_ns() - start_ns);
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
  } catch (const std::exception& e) {
    std::fprintf(stderr, "lfcd: start-up failed: %s\n", e.what());
    return 1;
  }
}
