#include "logger/flight_logger.hpp"

#include "lfc/common/cli.hpp"
#include "lfc/common/clock.hpp"
#include "lfc/dds/idl_text.hpp"
#include "lfc/mcap/ros2.hpp"

#include "geometry_msgs/msg/PoseStampedPubSubTypes.h"
#include "lfc_msgs/msg/CommandAckPubSubTypes.h"
#include "lfc_msgs/msg/FleetCommandPubSubTypes.h"
#include "lfc_msgs/msg/CommandPubSubTypes.h"
#include "lfc_msgs/msg/FlightModePubSubTypes.h"
#include "lfc_msgs/msg/HealthPubSubTypes.h"
#include "lfc_msgs/msg/ObstacleArrayPubSubTypes.h"
#include "lfc_msgs/msg/PositionSetpointPubSubTypes.h"
#include "lfc_msgs/msg/ReferencePubSubTypes.h"
#include "nav_msgs/msg/OdometryPubSubTypes.h"

#include <spdlog/spdlog.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <ctime>
#include <filesystem>

namespace lfc::lfcd {
namespace fs = std::filesystem;
using eprosima::fastdds::dds::TopicDataType;

namespace {

/// A message type the logger can write: its names, its serialiser and its exact CDR size.
struct LoggedType {
  std::string ros_name;
  std::string dds_name;
  std::unique_ptr<TopicDataType> (*make)();
  std::size_t (*cdr_size)(const void*);
};

template <class PubSubT>
LoggedType logged_type(const char* ros_name) {
  using Msg = typename PubSubT::type;
  PubSubT probe;
  return {ros_name, probe.getName(), [] { return std::unique_ptr<TopicDataType>(new PubSubT()); },
          [](const void* m) { return Msg::getCdrSerializedSize(*static_cast<const Msg*>(m)) + 4; }};
}

const std::vector<LoggedType>& logged_types() {
  static const std::vector<LoggedType> types = {
      logged_type<geometry_msgs::msg::PoseStampedPubSubType>("geometry_msgs/msg/PoseStamped"),
      logged_type<nav_msgs::msg::OdometryPubSubType>("nav_msgs/msg/Odometry"),
      logged_type<lfc_msgs::msg::ReferencePubSubType>("lfc_msgs/msg/Reference"),
      logged_type<lfc_msgs::msg::PositionSetpointPubSubType>("lfc_msgs/msg/PositionSetpoint"),
      logged_type<lfc_msgs::msg::FlightModePubSubType>("lfc_msgs/msg/FlightMode"),
      logged_type<lfc_msgs::msg::HealthPubSubType>("lfc_msgs/msg/Health"),
      logged_type<lfc_msgs::msg::CommandPubSubType>("lfc_msgs/msg/Command"),
      logged_type<lfc_msgs::msg::CommandAckPubSubType>("lfc_msgs/msg/CommandAck"),
      logged_type<lfc_msgs::msg::FleetCommandPubSubType>("lfc_msgs/msg/FleetCommand"),
      logged_type<lfc_msgs::msg::ObstacleArrayPubSubType>("lfc_msgs/msg/ObstacleArray"),
  };
  return types;
}

std::string utc_stamp() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char b[32];
  std::strftime(b, sizeof b, "%Y%m%dT%H%M%SZ", &tm);
  return b;
}

}  // namespace

struct FlightLogger::Stream {
  std::string topic;
  const LoggedType* type = nullptr;
  std::unique_ptr<TopicDataType> serializer;
  Lane lane = Lane::kCommand;
  bool writer = false;
  mcap::OfferedQos qos;
  std::atomic<std::uint64_t> handed{0};   // producer side
  std::atomic<std::uint64_t> oversize{0};  // producer side
  std::uint64_t logged = 0;                // logger thread
  std::uint64_t outside = 0;               // logger thread: before the pre-arm window, or logging stopped
};

struct FlightLogger::LaneState {
  rt::SpscQueue<LogSample, 256> queue;
  // A view: on_sample points it at the claimed slot's bytes, so the sample is serialised where
  // the logger thread reads it (no copy). It never owns memory.
  eprosima::fastrtps::rtps::SerializedPayload_t payload;
  // The one thread that may produce into this lane (SPSC): the first to hand a sample over
  // after construction or start(). Another thread's samples are refused and counted.
  std::atomic<std::thread::id> producer{};
  std::atomic<std::uint64_t> wrong_thread{0};
  LaneState() = default;
  LaneState(const LaneState&) = delete;
  LaneState& operator=(const LaneState&) = delete;
  ~LaneState() {
    payload.data = nullptr;  // the slot's, not the payload's to free
    payload.max_size = 0;
  }
};

FlightLogger::FlightLogger(const DaemonConfig& config, rt::LatestValue<ReferenceState>& reference)
    : cfg_(config), reference_(reference) {
  streams_.reserve(kMaxStreams);
  for (auto& l : lanes_) l = std::make_unique<LaneState>();
}

FlightLogger::~FlightLogger() { stop(); }

int FlightLogger::attach(const std::string& topic, const std::string& type_name, bool writer, const EndpointQos& qos) {
  if (!cfg_.logging.enabled || streams_.size() >= kMaxStreams) return -1;
  const auto& types = logged_types();
  const auto t = std::find_if(types.begin(), types.end(), [&](const LoggedType& l) { return l.dds_name == type_name; });
  if (t == types.end()) {
    spdlog::warn("onboard log: {} ({}) is not logged: no MCAP schema for its type", topic, type_name);
    return -1;
  }
  auto s = std::make_unique<Stream>();
  s->topic = topic;
  s->type = &*t;
  s->serializer = t->make();
  s->writer = writer;
  s->qos = {qos.reliable, qos.transient_local, qos.keep_last_depth};
  // One producer thread per lane: the mocap input takes the vehicle's poses; the telemetry
  // thread publishes every output but the acks; the command thread takes commands and
  // obstacles and writes the acks.
  const dds::TopicNames& n = cfg_.dds.topics;
  s->lane = topic == n.mocap_pose ? Lane::kMocap : (writer && topic != n.command_ack) ? Lane::kTelemetry : Lane::kCommand;
  streams_.push_back(std::move(s));
  return static_cast<int>(streams_.size() - 1);
}

void FlightLogger::on_sample(int id, const void* sample) noexcept {
  Stream& s = *streams_[static_cast<std::size_t>(id)];
  s.handed.fetch_add(1, std::memory_order_relaxed);
  const std::size_t size = s.type->cdr_size(sample);
  if (size > LogSample::kMaxBytes) {
    s.oversize.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  LaneState& lane = *lanes_[static_cast<std::size_t>(s.lane)];
  const std::thread::id me = std::this_thread::get_id();
  std::thread::id owner = lane.producer.load(std::memory_order_acquire);
  if (owner != me && !(owner == std::thread::id{} && lane.producer.compare_exchange_strong(owner, me))) {
    // A second producer would break the lane's single-producer queue: refused, never queued.
    lane.wrong_thread.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  LogSample* slot = lane.queue.try_claim();
  if (slot == nullptr) return;  // full: counted by the queue
  lane.payload.data = slot->bytes.data();
  lane.payload.max_size = static_cast<std::uint32_t>(LogSample::kMaxBytes);
  lane.payload.length = 0;
  lane.payload.pos = 0;
  if (!s.serializer->serialize(const_cast<void*>(sample), &lane.payload)) {
    s.oversize.fetch_add(1, std::memory_order_relaxed);
    return;  // the slot stays unclaimed
  }
  slot->stamp_ns = realtime_now_ns();
  slot->stream = static_cast<std::uint16_t>(id);
  slot->size = lane.payload.length;
  lane.queue.commit();
}

void FlightLogger::start() {
  // Whatever handed samples over during start-up (a constructor publishing) owns no lane: each
  // lane goes to the first thread that produces into it from here on.
  for (auto& l : lanes_) l->producer.store(std::thread::id{}, std::memory_order_release);
  if (!cfg_.logging.enabled) return;
  // Said once at start, not only at the first arming: an unwritable folder is a warning, the
  // daemon runs (and each arming tries again). The folder itself is made at the first arming.
  fs::path existing = fs::absolute(cfg_.logging.folder);
  std::error_code ec;
  while (!fs::exists(existing, ec) && existing.has_parent_path() && existing != existing.parent_path()) {
    existing = existing.parent_path();
  }
  if (::access(existing.c_str(), W_OK) != 0) {
    spdlog::warn("onboard log: logging.folder {} cannot be written ({}: {}): flights will not be logged",
                 cfg_.logging.folder, existing.string(), std::strerror(errno));
  }
  spdlog::info("onboard log: {} ({} s before arming, {} s after disarming, {} MB files{})", cfg_.logging.folder,
               cfg_.logging.pre_arm_s, cfg_.logging.post_disarm_s, cfg_.logging.max_file_mb,
               cfg_.logging.rotate ? ", rotated" : "");
  thread_ = std::thread([this] { loop(); });
}

void FlightLogger::stop() {
  stop_.store(true);
  if (thread_.joinable()) thread_.join();
}

void FlightLogger::loop() {
  while (!stop_.load()) {
    drain(mono_now_ns());
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  // The last samples (the daemon's final mode and acks are published before stop()).
  drain(mono_now_ns());
  if (file_) close_file();
  for (const Pending& p : before_arming_) ++streams_[p.stream]->outside;
  before_arming_.clear();
}

void FlightLogger::drain(std::int64_t now_ns) {
  ReferenceState r;
  const bool armed = reference_.read(r) > 0 && r.state != flight::State::kDisarmed;
  if (armed && phase_ == Phase::kIdle) {
    open_file();
  } else if (armed && phase_ == Phase::kTrailing) {
    phase_ = Phase::kFlying;  // armed again within post_disarm_s: the same flight
  } else if (!armed && phase_ == Phase::kFlying) {
    phase_ = Phase::kTrailing;
    trail_until_ns_ = now_ns + static_cast<std::int64_t>(cfg_.logging.post_disarm_s * 1e9);
  } else if (!armed && phase_ == Phase::kStopped) {
    phase_ = Phase::kIdle;  // the next arming tries again
  }
  for (auto& lane : lanes_) {
    while (const LogSample* s = lane->queue.front()) {
      take(*s);
      lane->queue.pop();
    }
  }
  if (phase_ == Phase::kTrailing && now_ns >= trail_until_ns_) {
    close_file();
    phase_ = Phase::kIdle;
  }
  if (phase_ == Phase::kIdle) {
    const std::int64_t keep_from = realtime_now_ns() - static_cast<std::int64_t>(cfg_.logging.pre_arm_s * 1e9);
    while (!before_arming_.empty() && before_arming_.front().stamp_ns < keep_from) {
      ++streams_[before_arming_.front().stream]->outside;
      before_arming_.pop_front();
    }
  }
}

void FlightLogger::take(const LogSample& s) {
  switch (phase_) {
    case Phase::kIdle:
      before_arming_.push_back({s.stamp_ns, s.stream, std::vector<std::uint8_t>(s.bytes.begin(), s.bytes.begin() + s.size)});
      break;
    case Phase::kFlying:
    case Phase::kTrailing:
      write(s.stream, s.stamp_ns, s.bytes.data(), s.size);
      break;
    case Phase::kStopped:
      ++streams_[s.stream]->outside;
      break;
  }
}

void FlightLogger::write(std::uint16_t stream, std::int64_t stamp_ns, const std::uint8_t* data, std::size_t size) {
  if (!file_) {
    ++streams_[stream]->outside;
    return;
  }
  try {
    Stream& s = *streams_[stream];
    const auto t = static_cast<std::uint64_t>(stamp_ns);
    file_->write_message(channel_of_[stream], static_cast<std::uint32_t>(s.logged + 1), t, t, data, size);
    ++s.logged;
    if (static_cast<double>(file_->size_bytes()) >= cfg_.logging.max_file_mb * 1e6) {
      const std::string full = file_->path();
      close_file();
      if (cfg_.logging.rotate) {
        open_file();
      } else {
        spdlog::warn("onboard log: {} reached logging.max_file_mb ({} MB) and logging.rotate is false: "
                     "logging stopped for this flight", full, cfg_.logging.max_file_mb);
        phase_ = Phase::kStopped;
      }
    }
  } catch (const std::exception& e) {
    fail(e.what());
  }
}

void FlightLogger::open_file() {
  const bool new_flight = phase_ == Phase::kIdle;
  try {
    const fs::path folder(cfg_.logging.folder);
    fs::create_directories(folder);
    struct statvfs v {};
    if (::statvfs(folder.c_str(), &v) != 0) throw std::runtime_error(folder.string() + ": cannot read its free space");
    const double free_mb = static_cast<double>(v.f_bavail) * static_cast<double>(v.f_frsize) / 1e6;
    if (free_mb < cfg_.logging.min_free_mb) {
      throw std::runtime_error(folder.string() + ": " + std::to_string(static_cast<long>(free_mb)) +
                               " MB free, under logging.min_free_mb (" +
                               std::to_string(static_cast<long>(cfg_.logging.min_free_mb)) + ")");
    }
    if (new_flight) {
      flight_name_ = utc_stamp() + "_" + cfg_.vehicle.name;
      part_ = 0;
    }
    ++part_;
    apply_retention();
    const fs::path path = folder / (flight_name_ + (part_ > 1 ? "_part" + std::to_string(part_) : "") + ".mcap");
    mcap::WriterOptions o;
    o.library = std::string("lfcd ") + lfc::cli::version();
    o.chunk_size_bytes = 256 * 1024;  // at most this much lost if the daemon dies mid-flight
    file_ = std::make_unique<mcap::Writer>(path.string(), o);
    file_->add_metadata("lfc", {{"version", lfc::cli::version()},
                                {"writer", "lfcd onboard log"},
                                {"vehicle", cfg_.vehicle.name},
                                {"vehicle_file", cfg_.vehicle_file},
                                {"mission", cfg_.mission_name},
                                {"output_mode", to_string(cfg_.output_mode)},
                                {"topic_prefix", cfg_.dds.topics.command.substr(0, cfg_.dds.topics.command.rfind('/'))},
                                {"part", std::to_string(part_)}});
    std::map<std::string, std::uint16_t> schema_of;
    channel_of_.assign(streams_.size(), 0);
    for (std::size_t i = 0; i < streams_.size(); ++i) {
      const Stream& s = *streams_[i];
      auto sc = schema_of.find(s.type->ros_name);
      if (sc == schema_of.end()) {
        sc = schema_of.emplace(s.type->ros_name,
                               file_->add_schema(s.type->ros_name, "ros2idl", dds::ros2idl_schema(s.type->ros_name))).first;
      }
      // What the daemon's writers offer; for what it takes, the QoS it reads with.
      channel_of_[i] = file_->add_channel(sc->second, mcap::ros_topic_name(s.topic), "cdr",
                                          mcap::ros2_channel_metadata(s.topic, {s.qos}));
    }
    files_.push_back(path.string());
    spdlog::info("onboard log: {}", path.string());
    if (new_flight) phase_ = Phase::kFlying;
    while (!before_arming_.empty() && file_) {
      const Pending p = std::move(before_arming_.front());
      before_arming_.pop_front();
      write(p.stream, p.stamp_ns, p.bytes.data(), p.bytes.size());
    }
  } catch (const std::exception& e) {
    fail(e.what());
  }
}

void FlightLogger::close_file() {
  if (!file_) return;
  try {
    file_->close();
  } catch (const std::exception& e) {
    file_.reset();
    fail(e.what());
    return;
  }
  spdlog::info("onboard log: {} closed ({} messages, {} chunks)", file_->path(), file_->message_count(), file_->chunk_count());
  file_.reset();
}

void FlightLogger::fail(const std::string& what) {
  spdlog::warn("onboard log: {}; logging stopped for this flight (the daemon flies on)", what);
  failures_.push_back(what);
  file_.reset();  // the destructor does not throw; what it could not write is lost
  phase_ = Phase::kStopped;
  for (const Pending& p : before_arming_) ++streams_[p.stream]->outside;
  before_arming_.clear();
}

void FlightLogger::apply_retention() {
  const auto keep = static_cast<std::size_t>(cfg_.logging.keep_files);
  if (keep == 0) return;
  std::vector<fs::path> logs;
  for (const auto& e : fs::directory_iterator(cfg_.logging.folder)) {
    if (e.is_regular_file() && e.path().extension() == ".mcap") logs.push_back(e.path());
  }
  if (logs.size() < keep) return;
  std::sort(logs.begin(), logs.end());  // names start with the UTC time: oldest first
  for (std::size_t i = 0; i + keep <= logs.size(); ++i) {
    std::error_code ec;
    fs::remove(logs[i], ec);
    if (ec) spdlog::warn("onboard log: cannot delete {} (logging.keep_files): {}", logs[i].string(), ec.message());
  }
}

json::Json FlightLogger::summary() const {
  json::Json topics = json::Json::object();
  for (const auto& s : streams_) {
    topics[s->topic] = {{"ros_topic", mcap::ros_topic_name(s->topic)},
                        {"direction", s->writer ? "published" : "taken"},
                        {"handed_over", s->handed.load()},
                        {"too_large", s->oversize.load()},
                        {"logged", s->logged},
                        {"outside_flight", s->outside}};
  }
  json::Json lanes = json::Json::object();
  const char* names[kLanes] = {"mocap", "telemetry", "command"};
  for (std::size_t i = 0; i < kLanes; ++i) {
    lanes[names[i]] = {{"dropped_queue_full", lanes_[i]->queue.dropped()},
                       {"refused_wrong_thread", lanes_[i]->wrong_thread.load()}};
  }
  return {{"enabled", cfg_.logging.enabled}, {"folder", cfg_.logging.folder}, {"files", files_},
          {"failures", failures_}, {"lanes", lanes}, {"topics", topics}};
}

}  // namespace lfc::lfcd
