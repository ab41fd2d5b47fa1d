// lfc-topic record: MCAP in rosbag2's ros2 profile (lfc/mcap/ros2.hpp), CDR payloads, ros2idl
// schemas, zstd chunks with indexes.
//
// Losing nothing: each topic gets its reader the moment discovery first sees a writer of it
// (never waiting for the other topics), with the writers' reliability and durability, and
// without data sharing, so the samples a writer delivered are in the reader's own history
// even when that writer leaves before they are taken. Topics named on the command line are
// waited for during the whole recording; with none named, every topic of a known type that
// gets a writer is recorded.
#include "topic.hpp"

namespace lfc::topic {
namespace {

struct Recorded {
  std::unique_ptr<GenericReader> reader;
  std::uint16_t channel = 0;
  std::uint32_t sequence = 0;
  std::uint64_t count = 0;
};

class Recording {
 public:
  Recording(Context& c, const std::string& out) : c_(c), mcap_(out, writer_options()) {
    std::string vehicle = c.cfg.topics.command;  // "rt/<vehicle>/command"
    vehicle = vehicle.substr(0, vehicle.rfind('/'));
    if (vehicle.rfind("rt/", 0) == 0) vehicle = vehicle.substr(3);
    mcap_.add_metadata("lfc", {{"version", lfc::cli::version()},
                               {"writer", "lfc-topic record"},
                               {"vehicle", vehicle},
                               {"dds_domain_id", std::to_string(c.cfg.domain_id)}});
  }

  /// Opens a reader on `topic` if it has a writer of a known type and none is open yet.
  void open_if_seen(const std::string& topic) {
    if (by_topic_.count(topic) != 0) return;
    TopicSummary s;
    if (!c_.discovery.find(topic, s) || s.publishers == 0 || s.types.size() != 1) return;
    const TypeInfo* t = find_type_by_dds_name(s.types.front());
    if (!t) return;
    fdds::DataReaderQos q = adapted_reader_qos(*c_.participant, s);
    q.data_sharing().off();
    q.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
    auto r = std::make_unique<GenericReader>(*c_.participant, topic, *t, q);
    auto schema = schema_ids_.find(t->ros_name);
    if (schema == schema_ids_.end()) {
      schema = schema_ids_.emplace(t->ros_name, mcap_.add_schema(t->ros_name, "ros2idl", ros2idl_schema(*t))).first;
    }
    std::vector<mcap::OfferedQos> offered;
    for (const Endpoint& e : c_.discovery.writers_of(topic)) offered.push_back({e.reliable, e.transient_local, 0});
    Recorded rec;
    rec.channel = mcap_.add_channel(schema->second, mcap::ros_topic_name(topic), "cdr",
                                    mcap::ros2_channel_metadata(topic, offered));
    ws_.attach_condition(r->reader.get()->get_statuscondition());
    rec.reader = std::move(r);
    std::fprintf(stderr, "recording %s as %s (%s)\n", topic.c_str(), mcap::ros_topic_name(topic).c_str(),
                 t->ros_name.c_str());
    by_topic_.emplace(topic, std::move(rec));
  }

  /// Takes what every reader holds, up to `limit` messages in all (0: no limit).
  void take(long limit) {
    for (auto& [topic, rec] : by_topic_) {
      GenericReader& r = *rec.reader;
      while ((limit == 0 || total_ < limit) && r.reader.take_untyped(r.sample.get(), r.info)) {
        if (!r.info.valid_data || !r.sample.serialize(bytes_)) continue;
        const auto log_time = static_cast<std::uint64_t>(lfc::realtime_now_ns());
        const auto pub_time = static_cast<std::uint64_t>(r.info.source_timestamp.to_ns());
        mcap_.write_message(rec.channel, ++rec.sequence, log_time, pub_time, bytes_.data(), bytes_.size());
        ++rec.count;
        ++total_;
      }
    }
  }

  void check() const {
    for (const auto& [topic, rec] : by_topic_) check_qos(rec.reader->reader.status(), topic);
  }
  bool wait(double timeout_s) {
    if (by_topic_.empty()) {
      std::this_thread::sleep_for(std::chrono::duration<double>(timeout_s));
      return false;
    }
    return wait_any(ws_, timeout_s);
  }
  [[nodiscard]] bool has(const std::string& topic) const { return by_topic_.count(topic) != 0; }
  [[nodiscard]] long total() const { return total_; }
  [[nodiscard]] std::size_t topics() const { return by_topic_.size(); }
  void close() { mcap_.close(); }

 private:
  static mcap::WriterOptions writer_options() {
    mcap::WriterOptions o;
    o.library = std::string("lfc-topic ") + lfc::cli::version();
    return o;
  }
  Context& c_;
  mcap::Writer mcap_;
  std::map<std::string, Recorded> by_topic_;
  std::map<std::string, std::uint16_t> schema_ids_;
  fdds::WaitSet ws_;
  std::vector<std::uint8_t> bytes_;
  long total_ = 0;
};

}  // namespace

int cmd_record(Context& c, Args& a) {
  const std::string out = a.text("--out", "");
  if (out.empty()) throw UsageError("record needs --out FILE.mcap");
  const double duration = a.number("--duration", 0, 0, 1e9);
  const auto count = static_cast<long>(a.number("--count", 0, 0, 1e12));
  const double discover = a.number("--discover", 2.0, 0.1, 3600);
  const std::vector<std::string> named = a.rest();
  c.start();
  Recording rec(c, out);
  const std::int64_t start = lfc::mono_now_ns();
  auto elapsed_s = [start] { return static_cast<double>(lfc::mono_now_ns() - start) * 1e-9; };
  while (!g_stop && (count == 0 || rec.total() < count)) {
    if (duration > 0 && elapsed_s() >= duration) break;
    if (named.empty()) {
      for (const auto& t : c.discovery.topics()) rec.open_if_seen(t.topic);
      if (rec.topics() == 0 && elapsed_s() >= discover) {
        throw ToolError("no topic with a known type has a publisher on domain " + std::to_string(c.cfg.domain_id) +
                        " within " + Args::fmt(discover) + " s");
      }
    } else {
      for (const auto& t : named) rec.open_if_seen(t);
    }
    rec.check();
    if (rec.wait(0.02)) rec.take(count);
  }
  rec.take(count);
  rec.close();
  for (const auto& t : named) {
    if (!rec.has(t)) std::fprintf(stderr, "lfc-topic: %s never had a writer of a known type: not recorded\n", t.c_str());
  }
  std::fprintf(stderr, "recorded %ld messages on %zu topics to %s\n", rec.total(), rec.topics(), out.c_str());
  return rec.total() > 0 ? kOk : kFailed;
}

}  // namespace lfc::topic
