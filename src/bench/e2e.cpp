#include "e2e.hpp"

#include "lfc/common/clock.hpp"

#include <algorithm>
#include <chrono>
#include <csignal>
#include <thread>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace lfc::bench {

namespace {
can::SocketOptions receive_options() {
  can::SocketOptions o;
  o.timestamps = true;
  o.error_frames = false;
  return o;
}
}  // namespace

CanStamper::CanStamper(const std::string& interface, std::size_t capacity) : socket_(interface, receive_options()) {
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
    if (socket_.receive(f, 50) != can::IoStatus::ok) continue;
    frames_.fetch_add(1, std::memory_order_relaxed);
    if (!recording_.load(std::memory_order_acquire) || stamps_.size() == stamps_.capacity()) continue;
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

std::uint64_t match_e2e(const std::vector<std::int64_t>& sends, const std::vector<std::int64_t>& receives,
                        UsHistogram& into) {
  std::uint64_t unmatched = 0;
  auto rx = receives.begin();
  for (std::size_t i = 0; i < sends.size(); ++i) {
    rx = std::lower_bound(rx, receives.end(), sends[i]);
    const bool before_next = rx != receives.end() && (i + 1 == sends.size() || *rx < sends[i + 1]);
    if (before_next) {
      into.add_ns(*rx - sends[i]);
    } else {
      ++unmatched;
    }
  }
  return unmatched;
}

DaemonStage::DaemonStage(const DaemonStageConfig& cfg) : cfg_(cfg), stamper_(cfg.can_interface, std::size_t{1} << 20) {
  stamper_.start();
  ChildOptions daemon_opts;
  daemon_opts.stdout_file = cfg_.tmpdir + "/lfcd.log";
  lfcd_ = std::make_unique<Child>(std::vector<std::string>{cfg_.lfcd, "--config", cfg_.lfcd_config}, daemon_opts);
  ChildOptions pub_opts;
  pub_opts.stdin_pipe = true;
  pub_opts.stdout_file = cfg_.tmpdir + "/mocap_publisher.out";
  publisher_ = std::make_unique<Child>(
      std::vector<std::string>{cfg_.self_exe, "publish", "--domain", std::to_string(cfg_.domain), "--qos-file",
                               cfg_.qos_file, "--topic", cfg_.mocap_topic, "--rate-hz", "100", "--log-stamps", "1"},
      pub_opts);
  // lfcd's start-up and discovery (slow in the one-CPU guest).
  for (int waited = 0; waited < 4000; waited += 100) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    if (!lfcd_->running() || lfcd_->wait_for(0)) {
      throw std::runtime_error("lfcd (" + cfg_.lfcd + " --config " + cfg_.lfcd_config + ") ended at start-up:\n" + log_tail());
    }
  }
}

DaemonStage::~DaemonStage() {
  stamper_.stop();
}

void DaemonStage::run_slice(std::int64_t slice_ms) {
  const auto cpu0 = process_cpu_s(lfcd_->pid());
  const auto t0 = std::chrono::steady_clock::now();
  stamper_.set_recording(true);
  publisher_->send("r");
  std::this_thread::sleep_for(std::chrono::milliseconds(slice_ms));
  publisher_->send("p");
  std::this_thread::sleep_for(std::chrono::milliseconds(30));
  stamper_.set_recording(false);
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
  publisher_->send("q");
  if (!publisher_->wait_for(5000)) (void)publisher_->stop(SIGTERM, 2000);
  const int st = lfcd_->stop(SIGTERM, 10000);
  stamper_.stop();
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
  UsHistogram e2e(200'000);
  const auto sends = read_send_stamps(cfg_.tmpdir + "/mocap_publisher.out");
  const std::uint64_t unmatched = match_e2e(sends, stamper_.stamps(), e2e);
  r.e2e = e2e.summary();
  r.can_backend = "SocketCAN " + cfg_.can_interface + " (kernel " + r.kernel + ")";
  r.daemon_note = "lfcd " + describe_status(st) + " after SIGTERM; " + std::to_string(sends.size()) + " mocap samples, " +
                  std::to_string(stamper_.frames()) + " CAN frames, " + std::to_string(unmatched) +
                  " samples without a frame before the next; alloc violations from lfcd's stats log line" +
                  (r.daemon_alloc_violations ? "" : " (none logged: run >= stats_log_period_s)");
}

}  // namespace lfc::bench
