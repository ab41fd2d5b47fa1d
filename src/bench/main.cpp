// lfc-bench [--duration-s N] [--slice-ms M] [--load] [--json FILE] [--config FILE] [--domain D]
//           [--can-period-us U] [--daemon PATH [--daemon-config FILE] [--can-backend B]
//                                [--vehicle LFC_SIM [--vehicle-config FILE]]]
// The latency benchmark's composition root (docs/benchmarks.md): measures, interleaved in slices
// of one run so every stage sees the same machine,
//   A  the bare DDS hop: a publisher process (`lfc-bench publish`, this binary) -> a WaitSet
//      subscriber here, with lfcd's QoS profile file, domain and stream profiles;
//   C  the wake-up latency of lfc::rt::RtThread periodic loops at each lfcd thread's SCHED_FIFO
//      priority, next to cyclictest at the same priority and interval;
//   B  (with --daemon PATH) lfcd end to end: a second publisher process on lfcd's mocap topic,
//      lfcd's four RT threads, the CAN frame seen by a raw socket on lfcd's interface (or, on a
//      kernel without CAN, by the far end of lfcd's in-memory bus), with lfcd's per-stage
//      stamps; plus lfcd's CPU time, resident memory and RT-loop allocation count (e2e.hpp);
//      with --vehicle, lfcd flies: armed, in MISSION on lfc-sim, which answers as flight
//      controller and ESCs on lfcd's bus and is the mocap system (flight.hpp);
// and reports p50/p99/p99.9/max, the ratios and the goals (information only: the exit
// status is 0 whatever the figures, 2 for a bad command line or config, 1 when a stage cannot
// run at all).

#include "cyclictest.hpp"
#include "dds_hop.hpp"
#include "e2e.hpp"
#include "process.hpp"
#include "report.hpp"
#include "wakeup.hpp"

#include "lfc/can/bus_config.hpp"
#include "lfc/can/socketcan.hpp"  // CanError
#include "lfc/common/cli.hpp"
#include "lfc/common/clock.hpp"
#include "lfc/common/config.hpp"
#include "lfc/dds/config.hpp"
#include "lfc/rt/alloc_guard.hpp"
#include "lfc/rt/thread.hpp"

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <string>
#include <sys/utsname.h>
#include <thread>
#include <unistd.h>
#include <vector>

namespace lfc::bench {
namespace {

constexpr std::int64_t kWakeLimitUs = 20'000;   // cyclictest -h limit and the loops' histograms
constexpr std::int64_t kHopLimitUs = 200'000;   // DDS hop / e2e histograms
const char* const kHopTopic = "rt/lfc_bench/hop_pose";

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

const char* const kUsage =
    "usage: lfc-bench [--duration-s N] [--slice-ms M] [--load] [--json FILE] [--config FILE]\n"
    "                 [--domain D] [--can-period-us U]\n"
    "                 [--daemon PATH [--daemon-config FILE] [--can-backend auto|socketcan|memory]\n"
    "                                [--vehicle LFC_SIM [--vehicle-config FILE]]]\n"
    "  --duration-s N     total run, split into rounds of slices (DDS hop, [lfcd,] lfc\n"
    "                     loops, cyclictest); at least 3; default: 6000 samples of each\n"
    "                     100 Hz stage (183 s, 244 s with --daemon)\n"
    "  --slice-ms M       slice length, 200..10000, default 1000\n"
    "  --load             stress-ng loads every CPU and the disk during the run\n"
    "  --json FILE        write the results as JSON\n"
    "  --config FILE      lfcd configuration giving domain, QoS file and thread priorities\n"
    "                     (default: config/lfcd.yaml, as lfcd's --config)\n"
    "  --domain D         DDS domain instead of the config's (0..232)\n"
    "  --can-period-us U  interval of the CAN loop probe (default 2500: 400 Hz motors output)\n"
    "  --daemon PATH      also run stage B through this lfcd binary; rounds get a fourth slice\n"
    "  --daemon-config F  lfcd's configuration (default: --config)\n"
    "  --can-backend B    stage B's CAN: socketcan (lfcd's can.interface: vcan0, can0, or a DroneCAN\n"
    "                     UDP multicast bus mcast:B), memory (lfcd's in-memory bus: DDS and thread\n"
    "                     stages on this host's scheduler, no real CAN), auto (default: memory when\n"
    "                     the interface is SocketCAN and the kernel has none)\n"
    "  --vehicle LFC_SIM  stage B flies: lfc-sim (this path; lfc-topic beside it commands the\n"
    "                     flight) is the vehicle on lfcd's bus and the mocap; lfcd armed, in MISSION\n"
    "                     for the whole run, landed at the end. Needs a bus both join: vcan0 where\n"
    "                     the kernel has CAN, or can.interface mcast:B\n"
    "  --vehicle-config F lfc-sim's configuration (default config/sim.yaml; its dds section and bus\n"
    "                     are replaced by lfcd's, its mocap latency set to 0)\n";

struct Options {
  std::optional<double> duration_s;  // default: kSamplesWanted samples of each 100 Hz stage
  std::int64_t slice_ms = 1000;
  bool load = false;
  std::string json_file;
  std::string config_file = "config/lfcd.yaml";  // as lfcd: no path into the source tree is compiled in
  std::optional<int> domain;
  std::int64_t can_period_us = 2500;
  std::string daemon;
  std::string daemon_config;
  std::string can_backend = "auto";
  bool can_backend_given = false;
  std::string vehicle;  // lfc-sim: stage B flies
  std::string vehicle_config = "config/sim.yaml";
  bool vehicle_config_given = false;
};

double parse_number(const std::string& flag, const std::string& text, double lo, double hi) {
  std::size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || !std::isfinite(v)) throw UsageError(flag + ": '" + text + "' is not a number");
  if (v < lo || v > hi) throw UsageError(flag + ": " + text + " is outside [" + std::to_string(static_cast<long long>(lo)) + ", " + std::to_string(static_cast<long long>(hi)) + "]");
  return v;
}

/// Throws UsageError worded as this program always worded it (`context` "publish" or "").
void check_parsed(const cli::Parsed& p, const CLI::App& app, const std::string& context) {
  const std::string lead = context.empty() ? "" : context + " ";
  if (p.error) {
    if (p.error->kind == cli::ArgError::Kind::kMissingValue) throw UsageError(lead + p.error->argument + ": missing value");
    throw UsageError(lead + p.error->message);
  }
  if (const std::vector<std::string> extra = cli::unknown(app); !extra.empty()) {
    throw UsageError((context.empty() ? "" : context + ": ") + "unknown argument '" + extra.front() + "'");
  }
}

/// What the command line asks for: a run (Options), the hop's publisher process (`lfc-bench
/// publish ...`, which the run starts itself) or the usage.
struct CommandLine {
  bool help = false;
  bool version = false;  ///< --version was given (and printed)
  bool publish = false;
  Options options;
  PublisherArgs publisher;
};

CommandLine parse_command_line(int argc, char** argv) {
  CommandLine line;
  Options& o = line.options;
  PublisherArgs& p = line.publisher;
  std::string duration, slice, domain, can_period;
  CLI::App app("the latency benchmark", "lfc-bench");
  cli::configure(app);
  CLI::Option* duration_opt = app.add_option("--duration-s", duration);
  CLI::Option* slice_opt = app.add_option("--slice-ms", slice);
  app.add_flag("--load", o.load);
  app.add_option("--json", o.json_file);
  app.add_option("--config", o.config_file);
  CLI::Option* domain_opt = app.add_option("--domain", domain);
  app.add_option("--daemon", o.daemon);
  app.add_option("--daemon-config", o.daemon_config);
  CLI::Option* backend_opt = app.add_option("--can-backend", o.can_backend);
  CLI::Option* period_opt = app.add_option("--can-period-us", can_period);
  app.add_option("--vehicle", o.vehicle);
  CLI::Option* vehicle_config_opt = app.add_option("--vehicle-config", o.vehicle_config);
  std::string pub_domain, pub_rate, pub_log_stamps;
  CLI::App* publish = app.add_subcommand("publish", "the DDS hop's publisher process");
  publish->set_help_flag();  // every argument of publish takes a value
  CLI::Option* pub_domain_opt = publish->add_option("--domain", pub_domain);
  publish->add_option("--qos-file", p.qos_file);
  publish->add_option("--topic", p.topic);
  CLI::Option* pub_rate_opt = publish->add_option("--rate-hz", pub_rate);
  publish->add_option("--log-stamps", pub_log_stamps);
  publish->add_option("--enclave", p.enclave);
  const cli::Parsed parsed = cli::parse(app, argc, argv);
  line.help = parsed.help;
  line.version = parsed.version;
  if (line.help || line.version) return line;
  line.publish = publish->parsed();
  check_parsed(parsed, app, line.publish ? "publish" : "");
  if (line.publish) {
    if (pub_domain_opt->count() > 0) p.domain_id = static_cast<int>(parse_number("--domain", pub_domain, 0, 232));
    if (pub_rate_opt->count() > 0) p.rate_hz = parse_number("--rate-hz", pub_rate, 1, 10000);
    p.log_stamps = pub_log_stamps == "1";
    if (p.qos_file.empty() || p.topic.empty()) throw UsageError("publish: --qos-file and --topic are required");
    return line;
  }
  if (duration_opt->count() > 0) o.duration_s = parse_number("--duration-s", duration, 3, 86400);
  if (slice_opt->count() > 0) o.slice_ms = static_cast<std::int64_t>(parse_number("--slice-ms", slice, 200, 10000));
  if (domain_opt->count() > 0) o.domain = static_cast<int>(parse_number("--domain", domain, 0, 232));
  if (backend_opt->count() > 0) {
    if (o.can_backend != "auto" && o.can_backend != "socketcan" && o.can_backend != "memory") {
      throw UsageError("--can-backend: '" + o.can_backend + "' is not one of auto, socketcan, memory");
    }
    o.can_backend_given = true;
  }
  if (period_opt->count() > 0) o.can_period_us = static_cast<std::int64_t>(parse_number("--can-period-us", can_period, 100, 100000));
  if (!o.daemon_config.empty() && o.daemon.empty()) throw UsageError("--daemon-config needs --daemon");
  if (o.can_backend_given && o.daemon.empty()) throw UsageError("--can-backend needs --daemon");
  o.vehicle_config_given = vehicle_config_opt->count() > 0;
  if (o.vehicle_config_given && o.vehicle.empty()) throw UsageError("--vehicle-config needs --vehicle");
  if (!o.vehicle.empty() && o.daemon.empty()) throw UsageError("--vehicle needs --daemon");
  if (!o.vehicle.empty() && o.can_backend == "memory") {
    throw UsageError("--vehicle with --can-backend memory: lfcd's in-memory bus has no far end a vehicle can join "
                     "(use vcan0, or can.interface mcast:B)");
  }
  if (o.daemon_config.empty()) o.daemon_config = o.config_file;
  return line;
}

std::string self_exe() {
  std::error_code ec;
  const auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) throw std::runtime_error("cannot resolve /proc/self/exe: " + ec.message());
  return p.string();
}

struct DaemonSetup {
  dds::DdsConfig dds;
  can::BusConfig can_bus;
  std::vector<std::pair<std::string, rt::ThreadConfig>> threads;
};

DaemonSetup load_daemon_setup(const std::string& path) {
  const config::Section root = config::Section::load_file(path);
  DaemonSetup s;
  s.dds = dds::DdsConfig::from_section(root.section("dds"));
  s.can_bus = can::bus_config_from_section(root.section("can"));
  const config::Section threads = root.section("threads");
  for (const char* key : {"mocap_input", "reference_generator", "position_loop", "can_interface"}) {
    s.threads.emplace_back(key, rt::ThreadConfig::from_section(threads.section(key)));
  }
  return s;
}

void sleep_ms(std::int64_t ms) { std::this_thread::sleep_for(std::chrono::milliseconds(ms)); }

int run(const Options& opt) {
  const DaemonSetup setup = load_daemon_setup(opt.config_file);
  const int domain = opt.domain.value_or(setup.dds.domain_id);
  if (!program_in_path("cyclictest")) throw std::runtime_error("cyclictest not found in PATH (Debian package rt-tests)");
  if (opt.load && !program_in_path("stress-ng")) throw std::runtime_error("--load: stress-ng not found in PATH");

  Results res;
  res.cpus = static_cast<int>(::sysconf(_SC_NPROCESSORS_ONLN));
  utsname un{};
  if (::uname(&un) == 0) res.kernel = std::string(un.release) + " " + un.machine;
  res.load = opt.load;
  res.slice_ms = opt.slice_ms;
  res.slices_per_round = opt.daemon.empty() ? 3 : 4;
  // Each stage runs one slice of every round: a 100 Hz stage gets duration / slices x 100 samples.
  // The default: every 100 Hz stage gets kSamplesWanted, the loops' first cycle of each slice
  // (not counted) included: ceil(6000 / 99) = 61 rounds of 1 s slices.
  const auto per_slice = std::max<std::int64_t>(1, opt.slice_ms / 10 - 1);
  const auto rounds_wanted = (static_cast<std::int64_t>(kSamplesWanted) + per_slice - 1) / per_slice;
  const double duration_s = opt.duration_s.value_or(
      static_cast<double>(rounds_wanted * opt.slice_ms * res.slices_per_round) / 1000.0);
  res.rounds = std::max(1, static_cast<int>(std::lround(duration_s * 1000.0 /
                                                        static_cast<double>(res.slices_per_round * opt.slice_ms))));
  res.duration_s = static_cast<double>(res.rounds * res.slices_per_round * opt.slice_ms) / 1000.0;
  res.can_backend = "none";
  res.can_backend_note = "stage B not requested (--daemon PATH)";
  res.daemon_note = "stage B (lfcd end to end) not run: give --daemon PATH";

  // Probes for stage C: every lfcd thread at its priority; the CAN loop at the output rate.
  std::vector<std::unique_ptr<LoopProbe>> probes;
  for (const auto& [name, tc] : setup.threads) {
    const std::int64_t interval = name == "can_interface" ? opt.can_period_us : tc.period_ns / 1000;
    if (tc.priority < 1) throw std::runtime_error(opt.config_file + ": threads." + name + ".priority is 0 (SCHED_OTHER): cyclictest needs 1..99");
    probes.push_back(std::make_unique<LoopProbe>(name, tc, interval, kWakeLimitUs));
  }
  (void)rt::lock_process_memory();

  // $TMPDIR (default /tmp) holds lfcd's stage file and the load's scratch files: in the QEMU test
  // guest /tmp is the host's over 9p, whose writes stall the guest; TMPDIR=/dev/shm avoids that.
  const char* tmp_env = std::getenv("TMPDIR");
  const std::string tmp_base = tmp_env != nullptr && *tmp_env != '\0' ? tmp_env : "/tmp";
  std::string tmpl = tmp_base + "/lfc-bench-XXXXXX";
  if (::mkdtemp(tmpl.data()) == nullptr) throw std::runtime_error("cannot create a temporary directory in " + tmp_base);
  const std::string tmpdir = tmpl;

  std::unique_ptr<Child> stress;
  if (opt.load) {
    const std::string timeout = std::to_string(static_cast<long long>(res.duration_s) + 60) + "s";
    stress = std::make_unique<Child>(std::vector<std::string>{"stress-ng", "--cpu", "0", "--io", "1", "--hdd", "1",
                                                              "--hdd-bytes", "64M", "--temp-path", tmpdir, "--timeout",
                                                              timeout, "--quiet"},
                                     ChildOptions{false, "/dev/null", true});
  }

  // Stage A: the subscriber here, the publisher as a separate process.
  // With dds.security.enclave in --config, both ends of the hop (and stage B's mocap publisher)
  // join with that enclave (lfc-keystore role bench): the cost of DDS Security, measured.
  dds::Participant participant(domain, setup.dds.qos_file, nullptr, setup.dds.enclave);
  std::fprintf(stderr, "lfc-bench: %s\n", participant.security_summary().c_str());
  res.dds_security = participant.security_summary();
  HopSubscriber hop(participant, kHopTopic, setup.threads.front().second, kHopLimitUs);
  hop.start();
  ChildOptions pub_opts;
  pub_opts.stdin_pipe = true;
  pub_opts.stdout_file = tmpdir + "/publisher.out";
  std::vector<std::string> pub_argv{self_exe(), "publish", "--domain", std::to_string(domain), "--qos-file",
                                    setup.dds.qos_file, "--topic", kHopTopic, "--rate-hz", "100"};
  if (!setup.dds.enclave.empty()) pub_argv.insert(pub_argv.end(), {"--enclave", setup.dds.enclave});
  Child publisher(pub_argv, pub_opts);
  for (int waited = 0; !hop.matched(); waited += 20) {
    if (waited > 15000 || !publisher.running() || publisher.wait_for(0)) {
      throw std::runtime_error("DDS hop: the publisher process did not match within 15 s on domain " +
                               std::to_string(domain) + " topic " + kHopTopic);
    }
    sleep_ms(20);
  }
  sleep_ms(300);  // the writer's side of discovery

  std::fprintf(stderr, "lfc-bench: %d rounds of %d x %lld ms (%s)\n", res.rounds, res.slices_per_round, static_cast<long long>(opt.slice_ms),
               opt.load ? "with stress-ng load" : "no load");
  std::unique_ptr<DaemonStage> daemon;
  if (!opt.daemon.empty()) {
    const DaemonSetup lfcd = load_daemon_setup(opt.daemon_config);
    // lfcd's can.interface decides between its two buses; auto falls back to memory only for a
    // SocketCAN interface on a kernel without CAN.
    const bool mcast = !can::parse_bus_name(lfcd.can_bus.interface).is_socketcan();
    const CanBackend bus = mcast ? CanBackend::udp_multicast : CanBackend::socketcan;
    const CanBackend backend = opt.can_backend == "memory"      ? CanBackend::memory
                               : opt.can_backend == "socketcan" ? bus
                               : mcast || kernel_has_can()      ? bus
                                                                : CanBackend::memory;
    std::fprintf(stderr, "lfc-bench: stage B CAN backend %s%s\n", to_string(backend),
                 opt.can_backend != "auto"              ? ""
                 : backend == CanBackend::memory        ? " (auto: this kernel has no SocketCAN)"
                 : backend == CanBackend::udp_multicast ? " (auto: lfcd's can.interface is a UDP multicast bus)"
                                                        : " (auto: the kernel has SocketCAN)");
    DaemonStageConfig dc;
    dc.lfcd = opt.daemon;
    dc.lfcd_config = opt.daemon_config;
    dc.self_exe = self_exe();
    dc.tmpdir = tmpdir;
    dc.backend = backend;
    dc.can_interface = lfcd.can_bus.interface;
    dc.mcast = lfcd.can_bus.mcast;
    dc.qos_file = lfcd.dds.qos_file;
    dc.mocap_topic = lfcd.dds.topics.mocap_pose;
    dc.domain = lfcd.dds.domain_id;
    dc.enclave = lfcd.dds.mocap_open ? std::string() : setup.dds.enclave;  // mocap open: a driver outside the keystore
    if (!opt.vehicle.empty()) {
      if (backend == CanBackend::memory) {
        throw std::runtime_error("--vehicle: lfcd's can.interface " + lfcd.can_bus.interface +
                                 " is SocketCAN and this kernel has none: fly on can.interface mcast:B in "
                                 "--daemon-config, or inside scripts/vcan-run");
      }
      dc.vehicle = opt.vehicle;
      dc.vehicle_config = opt.vehicle_config;
      dc.topic_tool = (std::filesystem::path(opt.vehicle).parent_path() / "lfc-topic").string();
      if (::access(dc.topic_tool.c_str(), X_OK) != 0) {
        throw std::runtime_error("--vehicle " + opt.vehicle + ": no lfc-topic beside it (" + dc.topic_tool +
                                 "), which commands the flight");
      }
      dc.mission_s = res.duration_s + 60.0;  // the whole run in MISSION, with room to spare
    }
    try {
      daemon = std::make_unique<DaemonStage>(dc);
    } catch (const can::CanError& e) {
      if (backend == CanBackend::udp_multicast) throw std::runtime_error(std::string("stage B: ") + e.what());
      throw std::runtime_error(std::string("stage B with --can-backend socketcan needs SocketCAN: ") + e.what() +
                               " (on a kernel without CAN: --can-backend memory, can.interface mcast:B, or "
                               "scripts/vcan-run -- lfc-bench ...)");
    }
  }
  const std::int64_t slice_ns = opt.slice_ms * 1'000'000;
  for (int round = 0; round < res.rounds; ++round) {
    // A: DDS hop.
    hop.set_recording(true);
    publisher.send("r");
    sleep_ms(opt.slice_ms);
    publisher.send("p");
    sleep_ms(30);  // the last sample in flight
    hop.set_recording(false);

    // B: lfcd end to end.
    if (daemon) daemon->run_slice(opt.slice_ms);

    // C1: lfc's RT loops, all at once, with the allocation guard armed.
    rt::alloc_guard::arm();
    run_rt_slice(probes, slice_ns);
    rt::alloc_guard::disarm();

    // C2: cyclictest, one process per loop, all at once.
    std::vector<std::unique_ptr<Child>> cts;
    std::vector<std::string> files;
    for (std::size_t i = 0; i < probes.size(); ++i) {
      CyclictestSpec spec;
      spec.priority = probes[i]->thread.priority;
      spec.interval_us = probes[i]->interval_us;
      spec.loops = std::max<std::int64_t>(1, opt.slice_ms * 1000 / spec.interval_us);
      spec.limit_us = kWakeLimitUs;
      spec.histfile = tmpdir + "/ct" + std::to_string(i) + ".hist";
      files.push_back(spec.histfile);
      cts.push_back(start_cyclictest(spec));
    }
    for (std::size_t i = 0; i < cts.size(); ++i) {
      const auto st = cts[i]->wait_for(static_cast<int>(opt.slice_ms) + 10000);
      if (!st) {
        (void)cts[i]->stop(SIGINT, 2000);
      } else if (*st != 0) {
        throw std::runtime_error("cyclictest for " + probes[i]->name + " ended with " + describe_status(*st) +
                                 " (needs root or CAP_SYS_NICE for SCHED_FIFO)");
      }
      parse_cyclictest_us_histogram(files[i], probes[i]->cyclictest_hist);
      std::filesystem::remove(files[i]);
    }
  }

  publisher.send("q");
  if (!publisher.wait_for(5000)) (void)publisher.stop(SIGTERM, 2000);
  hop.stop();
  if (daemon) daemon->finish(res);
  if (stress) (void)stress->stop(SIGTERM, 5000);

  res.dds_hop = hop.histogram().summary();
  res.dds_received = hop.received();
  for (const auto& p : probes) {
    res.loops.push_back({p->name, p->thread.priority, p->interval_us, p->got_fifo, p->rt_hist.summary(),
                         p->cyclictest_hist.summary()});
  }
  res.bench_rt_alloc_violations = rt::alloc_guard::counters().violations;
  evaluate_goals(res);
  std::fputs(format_table(res).c_str(), stdout);
  if (!opt.json_file.empty()) {
    std::ofstream js(opt.json_file);
    js << format_json(res);
    if (!js) throw std::runtime_error("--json " + opt.json_file + ": cannot write");
  }
  std::error_code ec;
  std::filesystem::remove_all(tmpdir, ec);
  return 0;
}

}  // namespace
}  // namespace lfc::bench

int main(int argc, char** argv) {
  using namespace lfc::bench;
  try {
    const CommandLine line = parse_command_line(argc, argv);
    if (line.version) return 0;
    if (line.help) {
      std::fputs(kUsage, stdout);
      return 0;
    }
    if (line.publish) return run_publisher(line.publisher);
    return run(line.options);
  } catch (const UsageError& e) {
    std::fprintf(stderr, "lfc-bench: %s\n%s", e.what(), kUsage);
    return 2;
  } catch (const lfc::config::ConfigError& e) {
    std::fprintf(stderr, "lfc-bench: bad config: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "lfc-bench: %s\n", e.what());
    return 1;
  }
}
