#include "e2e.hpp"

#include "lfc/can/dronecan/messages.hpp"
#include "lfc/can/open_transport.hpp"
#include "lfc/common/clock.hpp"

#include <linux/can.h>
#include <sys/types.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <csignal>
#include <thread>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace lfc::bench {

static_assert(kAttitudeSetpointDtid == dronecan::AttitudeSetpoint::kDtid, "stages.hpp: lfc.AttitudeSetpoint DTID");
static_assert(kRawCommandDtid == dronecan::RawCommand::kDtid, "stages.hpp: esc.RawCommand DTID");

namespace {
can::SocketOptions receive_options() {
  can::SocketOptions o;
  o.timestamps = true;
  o.error_frames = false;
  return o;
}
}  // namespace

CanStamper::CanStamper(const std::string& interface, const can::MulticastOptions& mcast, std::size_t capacity)
    : bus_(can::open_transport(interface, receive_options(), mcast)) {
  stamps_.reserve(capacity);
}

CanStamper::~CanStamper() { stop(); }

void CanStamper::start() {
  stop_.store(false);
  thread_ = std::thread([this] { loop(); });
}

void CanStamper::stop() noexcept {
  stop_.store(true);
  if (thread_.joinable()) thread_.join();
}

void CanStamper::loop() noexcept {
  can::Frame f;
  while (!stop_.load(std::memory_order_acquire)) {
    if (bus_->receive(f, 50) != can::IoStatus::ok) continue;
    frames_.fetch_add(1, std::memory_order_relaxed);
    if (!recording_.load(std::memory_order_acquire) || stamps_.size() == stamps_.capacity()) continue;
    if (!f.extended || f.len == 0 || !is_command_transfer_end(f.id, f.data[f.len - 1])) continue;
    stamps_.push_back(f.stamp_ns != 0 ? f.stamp_ns : lfc::realtime_now_ns());
  }
}

std::vector<std::int64_t> read_send_stamps(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error("publisher send stamps " + path + ": cannot open");
  std::vector<std::int64_t> out;
  std::string line;
  int n = 0;
  while (std::getline(f, line)) {
    ++n;
    if (line.rfind("s ", 0) != 0) continue;  // "sent N" and other lines
    std::istringstream in(line.substr(2));
    std::int64_t v = 0;
    if (!(in >> v)) throw std::runtime_error("publisher send stamps " + path + ":" + std::to_string(n) + ": '" + line + "'");
    out.push_back(v);
  }
  std::sort(out.begin(), out.end());
  return out;
}

bool kernel_has_can() noexcept {
  const int fd = ::socket(PF_CAN, SOCK_RAW | SOCK_CLOEXEC, CAN_RAW);
  if (fd >= 0) {
    ::close(fd);
    return true;
  }
  return errno != EAFNOSUPPORT;
}

const char* to_string(CanBackend b) noexcept {
  switch (b) {
    case CanBackend::socketcan: return "socketcan";
    case CanBackend::udp_multicast: return "udp_multicast";
    case CanBackend::memory: return "memory";
  }
  return "?";
}

DaemonStage::DaemonStage(const DaemonStageConfig& cfg) : cfg_(cfg) {
  if (cfg_.backend != CanBackend::memory) {
    stamper_ = std::make_unique<CanStamper>(cfg_.can_interface, cfg_.mcast, std::size_t{1} << 20);
    stamper_->start();
  }
  if (flying()) {
    start_flight();
    return;
  }
  ChildOptions daemon_opts;
  daemon_opts.stdout_file = cfg_.tmpdir + "/lfcd.log";
  lfcd_ = std::make_unique<Child>(std::vector<std::string>{cfg_.lfcd, "--config", cfg_.lfcd_config, "--can-backend",
                                                           // lfcd's socketcan backend is its can.interface, mcast:B too
                                                           cfg_.backend == CanBackend::memory ? "memory" : "socketcan",
                                                           "--stage-stamps",
                                                           cfg_.tmpdir + "/lfcd_stages.txt"},
                                  daemon_opts);
  ChildOptions pub_opts;
  pub_opts.stdin_pipe = true;
  pub_opts.stdout_file = cfg_.tmpdir + "/mocap_publisher.out";
  std::vector<std::string> pub_argv{cfg_.self_exe, "publish", "--domain", std::to_string(cfg_.domain), "--qos-file",
                                    cfg_.qos_file, "--topic", cfg_.mocap_topic, "--rate-hz", "100", "--log-stamps", "1"};
  if (!cfg_.enclave.empty()) pub_argv.insert(pub_argv.end(), {"--enclave", cfg_.enclave});
  publisher_ = std::make_unique<Child>(pub_argv, pub_opts);
  // lfcd's start-up and discovery (slow in the one-CPU guest).
  for (int waited = 0; waited < 4000; waited += 100) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    if (!lfcd_->running() || lfcd_->wait_for(0)) {
      throw std::runtime_error("lfcd (" + cfg_.lfcd + " --config " + cfg_.lfcd_config + ") ended at start-up:\n" + log_tail());
    }
  }
}

DaemonStage::~DaemonStage() {
  if (stamper_) stamper_->stop();
}

bool DaemonStage::wait_log(const std::string& needle, int timeout_ms, std::size_t seen) {
  for (int waited = 0; waited <= timeout_ms; waited += 100) {
    if (lines_with(cfg_.tmpdir + "/lfcd.log", needle) > seen) return true;
    if (lfcd_->wait_for(0) || (sim_ && sim_->wait_for(0))) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return false;
}

void DaemonStage::start_flight() {
  flight_ = write_flight_configs({cfg_.lfcd_config, cfg_.vehicle_config, cfg_.tmpdir, cfg_.mission_s});
  const auto fail = [this](const std::string& why) {
    std::string sim_tail;
    std::ifstream f(cfg_.tmpdir + "/sim.log");
    for (std::string line; std::getline(f, line);) sim_tail = line;
    throw std::runtime_error("stage B flying: " + why + "\nlfcd's log:\n" + log_tail() + "lfc-sim's last line: " + sim_tail);
  };
  // One session for the whole flight, started first: a participant's start is the slow part.
  session_ = std::make_unique<CommandSession>(cfg_.topic_tool, flight_, cfg_.tmpdir);
  // The vehicle never waits for the companion computer: as in the SIL flights (sil-flight.sh) it
  // runs above lfcd's SCHED_FIFO threads when this process may give it that priority.
  std::vector<std::string> sim_argv;
  if (::geteuid() == 0) sim_argv = {"chrt", "-f", "40"};
  sim_argv.insert(sim_argv.end(), {cfg_.vehicle, "--config", flight_.sim_yaml, "--out", cfg_.tmpdir + "/sim",
                                   "--mocap-stamps", cfg_.tmpdir + "/sim_stamps.txt"});
  ChildOptions sim_opts;
  sim_opts.stdin_pipe = true;  // its fault commands: none are sent
  sim_opts.stdout_file = cfg_.tmpdir + "/sim.log";
  sim_opts.stderr_to_file = true;
  sim_ = std::make_unique<Child>(sim_argv, sim_opts);
  ChildOptions daemon_opts;
  daemon_opts.stdout_file = cfg_.tmpdir + "/lfcd.log";
  daemon_opts.stderr_to_file = true;
  lfcd_ = std::make_unique<Child>(std::vector<std::string>{cfg_.lfcd, "--config", flight_.lfcd_yaml, "--can-backend",
                                                           "socketcan", "--stage-stamps", cfg_.tmpdir + "/lfcd_stages.txt"},
                                  daemon_opts);
  for (const char* link : {"mocap receiving", "CAN: flight controller online", "CAN: ESCs online"}) {
    if (!wait_log(link, 60000)) fail(std::string("lfcd did not log '") + link + "' within 60 s");
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(1000));  // the mocap rate's window (arming needs it)
  // As an operator does: retry while lfcd refuses for a reason that settles, for up to 60 s.
  std::string reply;
  bool armed = false, airborne = false;
  for (int attempt = 0; attempt < 30 && !airborne; ++attempt) {
    if (!armed) armed = session_->command("arm", 15000, reply);
    if (armed) airborne = session_->command("takeoff", 15000, reply);
    if (armed && !airborne && !line_with(cfg_.tmpdir + "/lfcd.log", "transition ARMED -> DISARMED").empty()) armed = false;
    if (!airborne) std::this_thread::sleep_for(std::chrono::milliseconds(2000));
  }
  if (!airborne) fail("no takeoff within 30 attempts (last: " + reply + ")");
  if (!wait_log("transition TAKEOFF -> HOLD", 60000)) fail("no HOLD within 60 s of the takeoff");
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));  // the hover settles
  if (!session_->command("start_trajectory --trajectory " + flight_.mission, 15000, reply)) {
    fail("start_trajectory refused: " + reply);
  }
  if (!wait_log("-> MISSION", 10000)) fail("no MISSION within 10 s of start_trajectory");
  flight_note_ = "flying: armed, MISSION '" + flight_.mission + "' (mission_duration_s " +
                 std::to_string(static_cast<long long>(std::ceil(cfg_.mission_s))) + ") on lfc-sim (" +
                 can::parse_bus_name(cfg_.can_interface).describe() + ")";
}

void DaemonStage::land(Results& r) {
  std::string reply;
  const std::size_t disarms = lines_with(cfg_.tmpdir + "/lfcd.log", "-> DISARMED");  // a refused arm's among them
  const bool accepted = session_->command("land", 15000, reply);
  const bool disarmed = accepted && wait_log("-> DISARMED", 120000, disarms);
  r.daemon_armed = true;
  r.daemon_landed = disarmed;
  flight_note_ += disarmed ? "; landed and disarmed" : accepted ? "; land accepted, no DISARMED within 120 s" : "; land refused: " + reply;
  if (!left_mission_.empty()) flight_note_ += "; left MISSION during the run (" + left_mission_ + "): later slices not counted";
}

void DaemonStage::run_slice(std::int64_t slice_ms) {
  if (flying() && left_mission_.empty()) {
    left_mission_ = line_with(cfg_.tmpdir + "/lfcd.log", "transition MISSION -> ");
    if (!left_mission_.empty()) std::fprintf(stderr, "lfc-bench: stage B: lfcd left MISSION: %s\n", left_mission_.c_str());
  }
  if (!left_mission_.empty()) {  // the rest would not measure the mission's chain
    std::this_thread::sleep_for(std::chrono::milliseconds(slice_ms));
    return;
  }
  const auto cpu0 = process_cpu_s(lfcd_->pid());
  const auto t0 = std::chrono::steady_clock::now();
  const std::int64_t window_start = lfc::realtime_now_ns();
  if (stamper_) stamper_->set_recording(true);
  if (publisher_) publisher_->send("r");
  std::this_thread::sleep_for(std::chrono::milliseconds(slice_ms));
  if (publisher_) publisher_->send("p");
  send_windows_.emplace_back(window_start, lfc::realtime_now_ns());
  std::this_thread::sleep_for(std::chrono::milliseconds(30));
  if (stamper_) stamper_->set_recording(false);
  windows_.emplace_back(window_start, lfc::realtime_now_ns());
  const auto cpu1 = process_cpu_s(lfcd_->pid());
  if (!cpu0 || !cpu1) throw std::runtime_error("lfcd ended during the run:\n" + log_tail());
  cpu_s_ += *cpu1 - *cpu0;
  wall_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::string DaemonStage::log_tail() const {
  std::ifstream f(cfg_.tmpdir + "/lfcd.log");
  std::vector<std::string> lines;
  std::string line;
  while (std::getline(f, line)) lines.push_back(line);
  std::string out;
  for (std::size_t i = lines.size() > 10 ? lines.size() - 10 : 0; i < lines.size(); ++i) out += "  " + lines[i] + "\n";
  return out.empty() ? "  (no output)\n" : out;
}

void DaemonStage::finish(Results& r) {
  if (const auto mem = process_memory(lfcd_->pid())) {
    r.daemon_rss_mib = mem->rss;
    r.daemon_peak_rss_mib = mem->peak_rss;
  }
  if (flying()) land(r);
  if (publisher_) {
    publisher_->send("q");
    if (!publisher_->wait_for(5000)) (void)publisher_->stop(SIGTERM, 2000);
  }
  const int st = lfcd_->stop(SIGTERM, 10000);
  if (sim_) (void)sim_->stop(SIGTERM, 10000);  // writes its send stamps at exit
  if (stamper_) stamper_->stop();
  r.daemon_ran = true;
  if (wall_s_ > 0.0) r.daemon_cpu_percent = 100.0 * cpu_s_ / wall_s_;
  // lfcd's periodic statistics line ends with "alloc violations N" (every stats_log_period_s).
  std::ifstream log(cfg_.tmpdir + "/lfcd.log");
  std::string line;
  const std::string tag = "alloc violations ";
  while (std::getline(log, line)) {
    const auto at = line.rfind(tag);
    if (at != std::string::npos) r.daemon_alloc_violations = std::stoull(line.substr(at + tag.size()));
  }
  constexpr std::int64_t kLimitUs = 200'000;
  UsHistogram e2e(kLimitUs);
  // Only what was sent inside a stage-B slice counts (flying, lfc-sim sends all the time).
  const auto in_slice = [this](std::int64_t t) {
    for (const auto& [from, to] : send_windows_) {
      if (t >= from && t <= to) return true;
    }
    return false;
  };
  std::vector<std::int64_t> sends;
  for (const std::int64_t t : read_send_stamps(cfg_.tmpdir + (flying() ? "/sim_stamps.txt" : "/mocap_publisher.out"))) {
    if (in_slice(t)) sends.push_back(t);
  }
  StageFile stages = read_stage_file(cfg_.tmpdir + "/lfcd_stages.txt");
  std::erase_if(stages.records, [&in_slice](const StageRecord& rec) { return !in_slice(rec.sent_realtime_ns); });
  // The CAN receive stamps: the benchmark's socket, or the memory bus's far end inside lfcd
  // (kept to the recording windows, as the socket's are).
  std::vector<std::int64_t> receives;
  std::uint64_t frames = 0;
  if (stamper_) {
    receives = stamper_->stamps();
    frames = stamper_->frames();
  } else {
    frames = stages.receipts.size() + stages.other_receipts;
    for (const std::int64_t t : stages.receipts) {
      for (const auto& [from, to] : windows_) {
        if (t >= from && t <= to) {
          receives.push_back(t);
          break;
        }
      }
    }
  }
  std::sort(receives.begin(), receives.end());
  const std::uint64_t unmatched = match_e2e(sends, receives, e2e);
  r.e2e = e2e.summary();
  std::uint64_t no_receive = 0;
  r.e2e_stages = stage_breakdown(stages.records, receives, kLimitUs, no_receive);
  r.chain = chain_summary(stages.records, kLimitUs);
  r.can_backend = to_string(cfg_.backend);
  r.can_backend_note =
      cfg_.backend == CanBackend::socketcan
          ? "SocketCAN " + cfg_.can_interface + " (kernel " + r.kernel + "), CAN receive = kernel stamp at a raw socket"
      : cfg_.backend == CanBackend::udp_multicast
          ? can::parse_bus_name(cfg_.can_interface).describe() + " on " + cfg_.mcast.interface_address +
                " (kernel " + r.kernel + "), CAN receive = kernel stamp (SO_TIMESTAMPNS) at another member of the "
                "group; a simulation transport, not the judged CAN path (vcan is)"
          : std::string("in-memory bus inside lfcd (lfc::can::MemoryBus; kernel ") + r.kernel +
                " has no CAN or --can-backend memory): DDS and thread stages on the host scheduler, CAN receive = "
                "the bus's receive stamp (at enqueue, as the kernel's on vcan), no wire time; not the judged CAN "
                "path (vcan is)";
  r.daemon_note = "lfcd " + describe_status(st) + " after SIGTERM, " +
                  (flying() ? flight_note_ + " (one AttitudeSetpoint per pose); "
                            : std::string("disarmed (one stop transfer per sample); ")) +
                  std::to_string(sends.size()) + " mocap samples, " + std::to_string(frames) + " CAN frames, " +
                  std::to_string(unmatched) + " samples without a command before the next; " +
                  std::to_string(stages.records.size()) + " stage records (" + std::to_string(stages.dropped_records) +
                  " dropped, " + std::to_string(no_receive) + " without a CAN receive" +
                  (stages.complete ? "" : ", file incomplete") +
                  "); alloc violations from lfcd's stats log line" +
                  (r.daemon_alloc_violations ? "" : " (none logged: run >= stats_log_period_s)");
}

}  // namespace lfc::bench
