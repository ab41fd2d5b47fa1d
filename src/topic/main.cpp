// lfc-topic: inspect, publish to and record the lfc DDS topics (and any ROS 2 / DDS publisher
// using the same types). Domain and QoS come from the daemon's configuration (--config, its
// `dds:` section) or --domain / --qos.
//
// Exit codes: 0 ok; 1 command failed (rejected command, no samples); 2 usage or configuration
// error; 3 DDS error (unknown topic, type mismatch, QoS incompatibility).
#include "lfc/common/cli.hpp"
#include "lfc/common/clock.hpp"
#include "lfc/dds/config.hpp"
#include "lfc/dds/conversions.hpp"
#include "lfc/dds/entities.hpp"
#include "lfc/dds/mcap.hpp"
#include "lfc/dds/type_registry.hpp"

#include "geometry_msgs/msg/PoseStampedPubSubTypes.h"
#include "lfc_msgs/msg/CommandAckPubSubTypes.h"
#include "lfc_msgs/msg/CommandPubSubTypes.h"
#include "discovery.hpp"

#include <fastdds/dds/core/condition/WaitSet.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>

#include <poll.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace {

using namespace lfc::dds;
using namespace lfc::dds::tool;
namespace fs = std::filesystem;

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }

constexpr int kOk = 0;
constexpr int kFailed = 1;
constexpr int kUsage = 2;
constexpr int kDds = 3;

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};
struct ToolError : std::runtime_error {  // DDS-level problem, exit 3
  using std::runtime_error::runtime_error;
};

const char* kUsageText = R"(usage: lfc-topic [--config FILE] [--domain N] [--qos FILE] COMMAND ...
  list [--duration S]                      topics and types on the domain, publisher/subscriber counts
  echo TOPIC [--json] [--count N] [--type T] [--timeout S]
                                           one line per sample; --json with the IDL's field names
  hz TOPIC [--duration S] [--window S] [--type T] [--timeout S]
                                           rate, min/max interval, jitter (printed every second)
  pub TOPIC --pose X Y Z [--yaw-deg D] [--rate HZ] [--count N] [--frame-id F]
                                           test pose (geometry_msgs/msg/PoseStamped, stamped now)
  pub TOPIC --command KIND [--altitude M] [--trajectory NAME] [--target X Y Z] [--speed MPS]
            [--duration S] [--request-id N] [--ack-timeout S]
                                           one lfc_msgs/msg/Command; waits for its CommandAck
            KIND: arm disarm takeoff land start_trajectory stop_trajectory kill
  command TOPIC [--ack-timeout S] [--timeout S]
                                           a session: one command per stdin line (KIND and the
                                           options of pub --command), one ack line printed each
  pub TOPIC --type T --example [--seed N] [--rate HZ] [--count N] [--qos-class stream|state|command]
            [--wait-subscribers N]         deterministic sample of any known type
  record --out FILE.mcap [TOPICS...] [--duration S] [--count N] [--discover S]
                                           MCAP with CDR payloads and ros2idl schemas
  export FILE.mcap --csv DIR               one CSV per topic, columns named by IDL field paths
  types                                    every known type (ROS name, DDS name)
common: --config FILE reads the daemon YAML's dds: section (domain_id, qos_file, topic_prefix)
)";

/// One (sub)command's words as CLI11 parsed them, read the way each command reads them:
/// option() gives an option's values when it was given, pop_front() the next positional word,
/// rest() what is left, refusing an --option that no command asked for (so `pub --pose` with
/// --altitude is an unknown option, as before).
class Args {
 public:
  /// `app`: the (sub)command; `root`: the whole command line, for the arguments no one took.
  Args(const CLI::App& root, const CLI::App& app, std::vector<std::string> words)
      : root_(root), app_(app), words_(std::move(words)) {}
  std::optional<std::vector<std::string>> option(const std::string& name, std::size_t n) {
    asked_.insert(name);
    return lfc::cli::values(app_, name, n);
  }
  bool flag(const std::string& name) { return option(name, 0).has_value(); }
  std::string text(const std::string& name, const std::string& fallback) {
    auto v = option(name, 1);
    return v ? (*v)[0] : fallback;
  }
  double number(const std::string& name, double fallback, double lo, double hi) {
    auto v = option(name, 1);
    if (!v) return fallback;
    return parse_number(name, (*v)[0], lo, hi);
  }
  static double parse_number(const std::string& name, const std::string& s, double lo, double hi) {
    std::size_t used = 0;
    double d = 0;
    try {
      d = std::stod(s, &used);
    } catch (...) {
      used = 0;
    }
    if (used != s.size() || !std::isfinite(d)) throw UsageError(name + ": '" + s + "' is not a number");
    if (d < lo || d > hi) throw UsageError(name + ": " + s + " is outside [" + fmt(lo) + ", " + fmt(hi) + "]");
    return d;
  }
  static std::string fmt(double d) {
    char b[32];
    std::snprintf(b, sizeof b, "%g", d);
    return b;
  }
  /// Remaining words; an unknown --option, or one this command did not ask for, is an error.
  std::vector<std::string> rest() const {
    std::vector<std::string> out = words_;
    for (const auto& w : lfc::cli::unknown(root_)) {
      if (w.rfind("--", 0) == 0) throw UsageError("unknown option " + w);
      out.push_back(w);
    }
    for (const CLI::Option* o : app_.get_options()) {
      if (o->nonpositional() && o->count() > 0 && asked_.count(o->get_name()) == 0) {
        throw UsageError("unknown option " + o->get_name());
      }
    }
    return out;
  }
  std::string pop_front(const char* what) {
    if (words_.empty()) throw UsageError(std::string("missing ") + what);
    std::string w = words_.front();
    words_.erase(words_.begin());
    return w;
  }

 private:
  const CLI::App& root_;
  const CLI::App& app_;
  std::vector<std::string> words_;
  std::set<std::string> asked_;
};

/// The options of one command request (pub --command, and each line of a command session).
void add_command_options(CLI::App& app) {
  for (const char* name : {"--altitude", "--trajectory", "--speed", "--duration", "--request-id", "--ack-timeout"}) {
    app.add_option(name);
  }
  app.add_option("--target")->type_size(3);
}

/// Throws UsageError for what CLI11 refused, worded as lfc-topic always worded it.
void check_parsed(const lfc::cli::Parsed& p, const CLI::App& app) {
  if (!p.error) return;
  if (p.error->kind != lfc::cli::ArgError::Kind::kMissingValue) throw UsageError(p.error->message);
  const std::string& name = p.error->argument;
  const CLI::Option* o = app.get_option_no_throw(name);
  for (const CLI::App* sub : app.get_subcommands({})) {
    if (o == nullptr) o = sub->get_option_no_throw(name);
  }
  const int n = o != nullptr ? o->get_items_expected_min() : 1;
  throw UsageError(name + " needs " + std::to_string(n) + " value(s)");
}

struct Context {
  DdsConfig cfg = DdsConfig::defaults();
  Discovery discovery;
  std::unique_ptr<Participant> participant;
  void start() { participant = std::make_unique<Participant>(cfg.domain_id, cfg.qos_file, &discovery); }
};

std::string known_topics_text(const Discovery& d) {
  std::string s;
  for (const auto& t : d.topics()) {
    if (t.publishers == 0) continue;
    s += s.empty() ? "" : ", ";
    s += t.topic;
  }
  return s.empty() ? "(none)" : s;
}

/// Finds the type of `topic`: from a discovered writer (waiting up to timeout_s), checked
/// against --type when both are known.
const TypeInfo& resolve_type(Context& c, const std::string& topic, const std::string& type_arg, double timeout_s,
                             TopicSummary& summary) {
  const TypeInfo* wanted = nullptr;
  if (!type_arg.empty()) {
    wanted = find_type_by_ros_name(type_arg);
    if (!wanted) wanted = find_type_by_dds_name(type_arg);
    if (!wanted) throw UsageError("unknown type " + type_arg + " (lfc-topic types lists the known ones)");
  }
  const bool seen = c.discovery.wait_for_writer(topic, timeout_s) && c.discovery.find(topic, summary);
  if (!seen) {
    if (wanted) {
      summary = TopicSummary{};
      summary.topic = topic;
      return *wanted;
    }
    throw ToolError("unknown topic " + topic + ": no publisher on domain " + std::to_string(c.cfg.domain_id) +
                    " within " + Args::fmt(timeout_s) + " s (publishers seen: " + known_topics_text(c.discovery) +
                    "); give --type to wait for one anyway");
  }
  if (summary.types.size() > 1) {
    std::string all;
    for (const auto& t : summary.types) all += (all.empty() ? "" : ", ") + t;
    throw ToolError("type mismatch on " + topic + ": endpoints use several types: " + all);
  }
  const TypeInfo* found = find_type_by_dds_name(summary.types.front());
  if (!found) {
    throw ToolError("topic " + topic + " has type " + summary.types.front() +
                    ", which lfc-topic does not know (lfc-topic types lists the known ones)");
  }
  if (wanted && wanted != found) {
    throw ToolError("type mismatch on " + topic + ": publishers use " + found->dds_name + ", --type asked for " +
                    wanted->dds_name);
  }
  return *found;
}

/// A reader QoS that matches what the topic's writers offer (like ros2 topic echo does).
fdds::DataReaderQos adapted_reader_qos(const Participant& p, const TopicSummary& s) {
  fdds::DataReaderQos q = p.reader_qos(QosClass::Stream);
  if (s.any_reliable_writer) q.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  if (s.any_transient_local_writer) q.durability().kind = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
  q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  q.history().depth = 100;
  return q;
}

void check_qos(const MatchStatus& st, const std::string& topic) {
  if (st.incompatible_count.load() > 0) {
    throw ToolError(std::string("QoS incompatibility on ") + topic + ": policy " +
                    qos_policy_name(st.last_incompatible_policy.load()) +
                    " of a remote endpoint does not match this one's (see config/qos/lfc_qos.xml)");
  }
}

/// One untyped reader plus a WaitSet, for echo/hz/record.
struct GenericReader {
  const TypeInfo& type;
  ReaderBase reader;
  OwnedSample sample;
  fdds::SampleInfo info;
  GenericReader(Participant& p, const std::string& topic, const TypeInfo& t, const fdds::DataReaderQos& q)
      : type(t), reader(p, topic, t.make_type(), QosClass::Stream, &q), sample(t) {
    reader.get()->get_statuscondition().set_enabled_statuses(fdds::StatusMask::data_available());
  }
};

/// Resolves the topic's type (resolve_type) and opens a reader matching its writers' QoS.
std::unique_ptr<GenericReader> open_reader(Context& c, const std::string& topic, const std::string& type_arg,
                                           double timeout_s) {
  TopicSummary s;
  const TypeInfo& t = resolve_type(c, topic, type_arg, timeout_s, s);
  return std::make_unique<GenericReader>(*c.participant, topic, t, adapted_reader_qos(*c.participant, s));
}

bool wait_any(fdds::WaitSet& ws, double timeout_s) {
  fdds::ConditionSeq active;
  const auto ns = static_cast<std::int64_t>(timeout_s * 1e9);
  const eprosima::fastrtps::Duration_t d(static_cast<std::int32_t>(ns / 1'000'000'000), static_cast<std::uint32_t>(ns % 1'000'000'000));
  return ws.wait(active, d) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK;
}

/// Waits for `count` matched endpoints; returns early (false) on a QoS incompatibility.
bool wait_matched(const MatchStatus& st, int count, double timeout_s) {
  const std::int64_t until = lfc::mono_now_ns() + static_cast<std::int64_t>(timeout_s * 1e9);
  while (st.matched.load() < count) {
    if (g_stop || st.incompatible_count.load() > 0 || lfc::mono_now_ns() >= until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

// --- commands ----------------------------------------------------------------------------------

int cmd_types() {
  for (const auto& t : all_types()) std::printf("%-40s %s\n", t.ros_name.c_str(), t.dds_name.c_str());
  return kOk;
}

int cmd_list(Context& c, Args& a) {
  const double duration = a.number("--duration", 2.0, 0.1, 3600);
  a.rest();
  c.start();
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(duration);
  while (!g_stop && std::chrono::steady_clock::now() < until) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  const auto topics = c.discovery.topics();
  std::printf("%-36s %-44s %4s %4s  %s\n", "TOPIC", "TYPE", "PUBS", "SUBS", "NOTE");
  for (const auto& t : topics) {
    std::string type = t.types.empty() ? "?" : t.types.front();
    std::string note;
    if (t.types.size() > 1) {
      note = "TYPE MISMATCH:";
      for (const auto& x : t.types) note += " " + x;
    } else if (!find_type_by_dds_name(type)) {
      note = "type not known to lfc-topic";
    }
    std::printf("%-36s %-44s %4d %4d  %s\n", t.topic.c_str(), type.c_str(), t.publishers, t.subscribers, note.c_str());
  }
  for (const auto& t : c.discovery.inconsistent_topics()) std::printf("inconsistent topic: %s\n", t.c_str());
  return kOk;
}

int cmd_echo(Context& c, Args& a) {
  const std::string topic = a.pop_front("TOPIC");
  const bool json = a.flag("--json");
  const auto count = static_cast<long>(a.number("--count", 0, 0, 1e12));
  const std::string type_arg = a.text("--type", "");
  const double timeout = a.number("--timeout", 3.0, 0.1, 3600);
  a.rest();
  c.start();
  const auto reader = open_reader(c, topic, type_arg, timeout);
  GenericReader& r = *reader;
  fdds::WaitSet ws;
  ws.attach_condition(r.reader.get()->get_statuscondition());
  long n = 0;
  while (!g_stop && (count == 0 || n < count)) {
    check_qos(r.reader.status(), topic);
    if (!wait_any(ws, 0.2)) continue;
    while ((count == 0 || n < count) && r.reader.take_untyped(r.sample.get(), r.info)) {
      std::printf("%s\n", r.sample.text(json ? TextStyle::Json : TextStyle::Plain).c_str());
      std::fflush(stdout);
      ++n;
    }
  }
  return n > 0 ? kOk : kFailed;
}

int cmd_hz(Context& c, Args& a) {
  const std::string topic = a.pop_front("TOPIC");
  const double duration = a.number("--duration", 0, 0, 1e9);
  const double window = a.number("--window", 2.0, 0.1, 60);
  const std::string type_arg = a.text("--type", "");
  const double timeout = a.number("--timeout", 3.0, 0.1, 3600);
  a.rest();
  c.start();
  const auto reader = open_reader(c, topic, type_arg, timeout);
  GenericReader& r = *reader;
  fdds::WaitSet ws;
  ws.attach_condition(r.reader.get()->get_statuscondition());
  lfc::mocap::RateMonitor rate(1e-3, 1e6, window);
  const std::int64_t start = lfc::mono_now_ns();
  std::int64_t next_print = start + 1'000'000'000;
  std::uint64_t total = 0;
  while (!g_stop) {
    check_qos(r.reader.status(), topic);
    const std::int64_t now = lfc::mono_now_ns();
    if (duration > 0 && static_cast<double>(now - start) * 1e-9 >= duration) break;
    if (wait_any(ws, 0.05)) {
      while (r.reader.take_untyped(r.sample.get(), r.info)) {
        rate.record(lfc::mono_now_ns());
        ++total;
      }
    }
    if (lfc::mono_now_ns() >= next_print) {
      next_print += 1'000'000'000;
      const auto st = rate.stats(lfc::mono_now_ns());
      std::printf("%s: rate %.3f Hz  min %.3f ms  max %.3f ms  jitter %.3f ms  window %zu  total %llu\n",
                  topic.c_str(), st.rate_hz, st.min_interval_s * 1e3, st.max_interval_s * 1e3, st.jitter_s * 1e3,
                  st.samples, static_cast<unsigned long long>(total));
      std::fflush(stdout);
    }
  }
  return total > 0 ? kOk : kFailed;
}

QosClass qos_for_topic(const Context& c, const std::string& topic, const std::string& explicit_class) {
  if (explicit_class == "stream") return QosClass::Stream;
  if (explicit_class == "state") return QosClass::State;
  if (explicit_class == "command") return QosClass::Command;
  if (!explicit_class.empty()) throw UsageError("--qos-class must be stream, state or command");
  for (const auto& spec : daemon_topics(c.cfg.topics)) {
    if (spec.name == topic) return spec.qos;
  }
  return QosClass::Stream;
}

void sleep_until_ns(std::int64_t t) {
  const std::int64_t now = lfc::mono_now_ns();
  if (t > now) std::this_thread::sleep_for(std::chrono::nanoseconds(t - now));
}

int pub_pose(Context& c, Args& a, const std::string& topic, const std::vector<std::string>& xyz) {
  Eigen::Vector3d p;
  for (int i = 0; i < 3; ++i) p[i] = Args::parse_number("--pose", xyz[static_cast<std::size_t>(i)], -1e4, 1e4);
  const double yaw = a.number("--yaw-deg", 0, -360, 360) * M_PI / 180.0;
  const double rate = a.number("--rate", 100, 0.1, 10000);
  const auto count = static_cast<long>(a.number("--count", 0, 0, 1e12));
  const std::string frame = a.text("--frame-id", c.cfg.world_frame_id);
  a.rest();
  c.start();
  Writer<geometry_msgs::msg::PoseStampedPubSubType> w(*c.participant, topic, qos_for_topic(c, topic, ""));
  geometry_msgs::msg::PoseStamped m;
  const Eigen::Quaterniond q(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
  const auto period_ns = static_cast<std::int64_t>(1e9 / rate);
  std::int64_t next = lfc::mono_now_ns();
  for (long i = 0; !g_stop && (count == 0 || i < count); ++i) {
    to_msg(p, q, lfc::realtime_now_ns(), frame, m);
    w.write(m);
    next += period_ns;
    sleep_until_ns(next);
  }
  return kOk;
}

/// The request `kind_text` plus the command options in `a` (--altitude, --trajectory, --target,
/// --speed, --duration, --request-id) describe. Throws UsageError on a bad value.
CommandRequest parse_command_request(Args& a, const std::string& kind_text) {
  CommandRequest r;
  r.kind = command_kind_from_string(kind_text);
  if (r.kind == CommandKind::Unknown) {
    // A number sends that raw kind (to test the daemon's rejection of unknown kinds).
    r.raw_kind = static_cast<std::uint8_t>(Args::parse_number("command kind", kind_text, 0, 255));
  } else {
    r.raw_kind = static_cast<std::uint8_t>(r.kind);
  }
  r.altitude_m = a.number("--altitude", 1.0, -1e6, 1e6);
  r.trajectory.assign(a.text("--trajectory", ""));
  if (auto t = a.option("--target", 3)) {
    for (int i = 0; i < 3; ++i) r.target_W_m[i] = Args::parse_number("--target", (*t)[static_cast<std::size_t>(i)], -1e6, 1e6);
  }
  r.speed_mps = a.number("--speed", 0.5, -1e6, 1e6);
  r.duration_s = a.number("--duration", 0, -1e6, 1e6);
  r.request_id = static_cast<std::uint32_t>(a.number("--request-id", static_cast<double>(lfc::mono_now_ns() % 1000000000), 0, 4294967295.0));
  return r;
}

/// The command writer and the ack reader of one participant: `pub --command` sends one request
/// through it, `command` a whole session's.
class CommandChannel {
 public:
  CommandChannel(Context& c, const std::string& topic)
      : topic_(topic),
        ack_topic_(c.cfg.topics.command_ack),
        domain_(c.cfg.domain_id),
        ack_qos_(make_ack_qos(c)),
        acks_(*c.participant, ack_topic_, QosClass::Command, &ack_qos_),
        writer_(*c.participant, topic, QosClass::Command) {}

  /// Waits up to match_timeout_s for the daemon's command reader (and, when an ack is wanted, its
  /// ack writer). Throws ToolError when no subscriber appears.
  void wait_for_daemon(double match_timeout_s, bool want_ack) {
    if (!wait_matched(writer_.status(), 1, match_timeout_s)) {
      check_qos(writer_.status(), topic_);
      throw ToolError("no subscriber on " + topic_ + " (domain " + std::to_string(domain_) + ") within " +
                      Args::fmt(match_timeout_s) + " s: is the daemon running?");
    }
    if (want_ack && !acks_matched_ && !wait_matched(acks_.status(), 1, match_timeout_s)) {
      check_qos(acks_.status(), ack_topic_);
      std::fprintf(stderr, "lfc-topic: warning: no publisher on %s yet; the ack may be missed\n", ack_topic_.c_str());
    }
    acks_matched_ = acks_matched_ || acks_.status().matched > 0;
  }

  /// Sends `r`, then (ack_timeout_s > 0) waits for its CommandAck, re-sending every 300 ms with
  /// the same request_id (the daemon de-duplicates): a reliable sample written while the reader
  /// was still matching this writer can be lost. Prints "sent ..." and "ack request_id N:
  /// accepted|rejected: REASON" (or a timeout line on stderr). kOk when accepted (or no ack
  /// wanted), kFailed when rejected or no ack came.
  int send(const CommandRequest& r, double ack_timeout_s) {
    lfc_msgs::msg::Command m;
    to_msg(r, m);
    if (!writer_.write(m)) throw ToolError("writing the command on " + topic_ + " failed");
    std::printf("sent %s (kind %u) request_id %u on %s\n", std::string(to_string(r.kind)).c_str(),
                static_cast<unsigned>(r.raw_kind), r.request_id, topic_.c_str());
    std::fflush(stdout);
    if (ack_timeout_s <= 0) return kOk;
    const std::int64_t until = lfc::mono_now_ns() + static_cast<std::int64_t>(ack_timeout_s * 1e9);
    std::int64_t resend_at = lfc::mono_now_ns() + 300'000'000;
    lfc_msgs::msg::CommandAck ack;
    fdds::SampleInfo info;
    while (!g_stop && lfc::mono_now_ns() < until) {
      while (acks_.take(ack, info)) {
        if (ack.request_id() != r.request_id) continue;
        // The daemon's reasons may carry their own "rejected: " prefix; print it once.
        std::string reason = ack.reason().to_string();
        if (reason.rfind("rejected: ", 0) == 0) reason.erase(0, 10);
        std::printf("ack request_id %u: %s%s%s\n", ack.request_id(), ack.accepted() ? "accepted" : "rejected",
                    ack.accepted() ? "" : ": ", reason.c_str());
        std::fflush(stdout);
        return ack.accepted() ? kOk : kFailed;
      }
      if (lfc::mono_now_ns() >= resend_at) {
        writer_.write(m);
        resend_at += 300'000'000;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    std::printf("ack request_id %u: timeout: no CommandAck on %s within %s s\n", r.request_id, ack_topic_.c_str(),
                Args::fmt(ack_timeout_s).c_str());
    std::fflush(stdout);
    return kFailed;
  }

 private:
  // Transient local: an ack the daemon wrote before its writer matched this reader still arrives.
  static fdds::DataReaderQos make_ack_qos(Context& c) {
    fdds::DataReaderQos q = c.participant->reader_qos(QosClass::Command);
    q.durability().kind = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
    return q;
  }

  std::string topic_;
  std::string ack_topic_;
  int domain_;
  fdds::DataReaderQos ack_qos_;
  Reader<lfc_msgs::msg::CommandAckPubSubType> acks_;
  Writer<lfc_msgs::msg::CommandPubSubType> writer_;
  bool acks_matched_ = false;
};

int pub_command(Context& c, Args& a, const std::string& topic, const std::string& kind_text) {
  const CommandRequest r = parse_command_request(a, kind_text);
  const double ack_timeout = a.number("--ack-timeout", 3.0, 0, 3600);
  const double match_timeout = a.number("--timeout", 3.0, 0.1, 3600);
  a.rest();
  c.start();
  CommandChannel channel(c, topic);
  channel.wait_for_daemon(match_timeout, ack_timeout > 0);
  // Give the daemon's side of discovery a moment before the first write.
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  return channel.send(r, ack_timeout);
}

/// Lines of stdin, read without blocking past a stop request: a poll every 200 ms checks
/// g_stop, so Ctrl-C ends a session that is waiting for input.
class StdinLines {
 public:
  /// The next line (without its newline) into `line`; false at end of input or once stopped.
  bool next(std::string& line) {
    while (true) {
      if (const auto nl = pending_.find('\n'); nl != std::string::npos) {
        line = pending_.substr(0, nl);
        pending_.erase(0, nl + 1);
        return true;
      }
      if (g_stop) return false;
      pollfd pfd{STDIN_FILENO, POLLIN, 0};
      const int ready = ::poll(&pfd, 1, 200);
      if (ready < 0 && errno != EINTR) return false;
      if (ready <= 0) continue;
      char buf[1024];
      const ssize_t n = ::read(STDIN_FILENO, buf, sizeof buf);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {  // end of input: a last line without a newline still counts
        if (pending_.empty()) return false;
        line.swap(pending_);
        pending_.clear();
        return true;
      }
      pending_.append(buf, static_cast<std::size_t>(n));
    }
  }

 private:
  std::string pending_;
};

/// `command TOPIC`: one participant for a whole session of commands read from stdin, one per
/// line: `KIND [--altitude M] ... [--ack-timeout S]` as for `pub --command`; blank lines and
/// lines starting with # are skipped. Prints "ready" once the participant exists, then for each
/// line the "sent" and "ack request_id N: accepted|rejected: REASON|timeout: ..." lines (a bad
/// line prints "error: line N: ..." and the session goes on). Ends at end of input or a signal;
/// exit 0 when every command was accepted, 1 otherwise. Starting a DDS participant is the slow
/// part on a small computer: a flight script keeps one of these open instead of one
/// `pub --command` per command.
int cmd_command(Context& c, Args& a) {
  const std::string topic = a.pop_front("TOPIC");
  const double match_timeout = a.number("--timeout", 10.0, 0.1, 3600);
  const double default_ack_timeout = a.number("--ack-timeout", 5.0, 0, 3600);
  a.rest();
  c.start();
  CommandChannel channel(c, topic);
  std::printf("ready\n");
  std::fflush(stdout);
  int status = kOk;
  std::string line;
  StdinLines input;
  for (long n = 1; input.next(line); ++n) {
    std::vector<std::string> words;
    std::istringstream in(line);
    for (std::string w; in >> w;) words.push_back(w);
    if (words.empty() || words[0][0] == '#') continue;
    try {
      CLI::App line_app("one command of the session", "command");
      lfc::cli::configure(line_app);
      line_app.set_help_flag();
      std::vector<std::string> line_words;
      line_app.add_option("words", line_words);
      add_command_options(line_app);
      check_parsed(lfc::cli::parse(line_app, std::move(words)), line_app);
      Args la(line_app, line_app, line_words);
      const std::string kind = la.pop_front("KIND");
      const CommandRequest r = parse_command_request(la, kind);
      const double ack_timeout = la.number("--ack-timeout", default_ack_timeout, 0, 3600);
      la.rest();
      channel.wait_for_daemon(match_timeout, ack_timeout > 0);
      if (channel.send(r, ack_timeout) != kOk) status = kFailed;
    } catch (const UsageError& e) {
      std::printf("error: line %ld: %s\n", n, e.what());
      std::fflush(stdout);
      status = kFailed;
    } catch (const ToolError& e) {
      std::printf("error: line %ld: %s\n", n, e.what());
      std::fflush(stdout);
      status = kFailed;
    }
  }
  return status;
}

int pub_example(Context& c, Args& a, const std::string& topic) {
  const std::string type_arg = a.text("--type", "");
  const TypeInfo* t = find_type_by_ros_name(type_arg);
  if (!t) t = find_type_by_dds_name(type_arg);
  if (!t) throw UsageError("--example needs --type with a known type, got '" + type_arg + "'");
  const auto seed = static_cast<std::uint32_t>(a.number("--seed", 1, 0, 1e6));
  const double rate = a.number("--rate", 10, 0.1, 10000);
  const auto count = static_cast<long>(a.number("--count", 0, 0, 1e12));
  const auto subs = static_cast<int>(a.number("--wait-subscribers", 0, 0, 100));
  const double timeout = a.number("--timeout", 10, 0.1, 3600);
  const QosClass qc = qos_for_topic(c, topic, a.text("--qos-class", ""));
  a.rest();
  c.start();
  WriterBase w(*c.participant, topic, t->make_type(), qc);
  if (subs > 0 && !wait_matched(w.status(), subs, timeout)) {
    check_qos(w.status(), topic);
    throw ToolError("fewer than " + std::to_string(subs) + " subscribers on " + topic + " within " + Args::fmt(timeout) + " s");
  }
  OwnedSample s(*t);
  t->fill_example(s.get(), seed);
  const auto period_ns = static_cast<std::int64_t>(1e9 / rate);
  std::int64_t next = lfc::mono_now_ns();
  for (long i = 0; !g_stop && (count == 0 || i < count); ++i) {
    check_qos(w.status(), topic);
    w.write_untyped(s.get());
    next += period_ns;
    sleep_until_ns(next);
  }
  // Let a reliable writer deliver before the process goes away.
  if (qc != QosClass::Stream) std::this_thread::sleep_for(std::chrono::milliseconds(300));
  return kOk;
}

int cmd_pub(Context& c, Args& a) {
  const std::string topic = a.pop_front("TOPIC");
  if (topic.rfind("rt/", 0) != 0) std::fprintf(stderr, "lfc-topic: note: %s has no rt/ prefix; ROS 2 nodes will not see it\n", topic.c_str());
  if (auto pose = a.option("--pose", 3)) return pub_pose(c, a, topic, *pose);
  if (auto cmd = a.option("--command", 1)) return pub_command(c, a, topic, (*cmd)[0]);
  if (a.flag("--example")) return pub_example(c, a, topic);
  throw UsageError("pub needs --pose X Y Z, --command KIND or --type T --example");
}

std::string sanitize(const std::string& topic) {
  std::string s;
  for (const char ch : topic) s += (std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-') ? ch : '_';
  return s;
}

int cmd_record(Context& c, Args& a) {
  const std::string out = a.text("--out", "");
  if (out.empty()) throw UsageError("record needs --out FILE.mcap");
  const double duration = a.number("--duration", 0, 0, 1e9);
  const auto count = static_cast<long>(a.number("--count", 0, 0, 1e12));
  const double discover = a.number("--discover", 2.0, 0.1, 3600);
  std::vector<std::string> topics = a.rest();
  c.start();
  if (topics.empty()) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(discover);
    while (!g_stop && std::chrono::steady_clock::now() < until) std::this_thread::sleep_for(std::chrono::milliseconds(50));
    for (const auto& t : c.discovery.topics()) {
      if (t.publishers > 0 && t.types.size() == 1 && find_type_by_dds_name(t.types.front())) topics.push_back(t.topic);
    }
    if (topics.empty()) throw ToolError("no topic with a known type has a publisher on domain " + std::to_string(c.cfg.domain_id));
  }
  McapWriter mcap(out);
  std::vector<std::unique_ptr<GenericReader>> readers;
  std::vector<std::uint16_t> channel_of;
  std::map<std::string, std::uint16_t> schema_ids;
  fdds::WaitSet ws;
  for (const auto& topic : topics) {
    readers.push_back(open_reader(c, topic, "", discover));
    const TypeInfo& t = readers.back()->type;
    auto it = schema_ids.find(t.ros_name);
    if (it == schema_ids.end()) it = schema_ids.emplace(t.ros_name, mcap.add_schema(t.ros_name, "ros2idl", ros2idl_schema(t))).first;
    channel_of.push_back(mcap.add_channel(it->second, topic, "cdr"));
    ws.attach_condition(readers.back()->reader.get()->get_statuscondition());
    std::fprintf(stderr, "recording %s (%s)\n", topic.c_str(), t.ros_name.c_str());
  }
  const std::int64_t start = lfc::mono_now_ns();
  long n = 0;
  std::vector<std::uint32_t> seq(readers.size(), 0);
  std::vector<std::uint8_t> bytes;
  while (!g_stop && (count == 0 || n < count)) {
    if (duration > 0 && static_cast<double>(lfc::mono_now_ns() - start) * 1e-9 >= duration) break;
    for (std::size_t i = 0; i < readers.size(); ++i) check_qos(readers[i]->reader.status(), readers[i]->reader.topic_name());
    if (!wait_any(ws, 0.05)) continue;
    for (std::size_t i = 0; i < readers.size(); ++i) {
      GenericReader& r = *readers[i];
      while ((count == 0 || n < count) && r.reader.take_untyped(r.sample.get(), r.info)) {
        if (!r.sample.serialize(bytes)) continue;
        const auto log_time = static_cast<std::uint64_t>(lfc::realtime_now_ns());
        const auto pub_time = static_cast<std::uint64_t>(r.info.source_timestamp.to_ns());
        mcap.write_message(channel_of[i], ++seq[i], log_time, pub_time, bytes.data(), bytes.size());
        ++n;
      }
    }
  }
  mcap.close();
  std::fprintf(stderr, "recorded %ld messages on %zu topics to %s\n", n, readers.size(), out.c_str());
  return n > 0 ? kOk : kFailed;
}

int cmd_export(Args& a) {
  const std::string file = a.pop_front("FILE.mcap");
  const std::string dir = a.text("--csv", "");
  if (dir.empty()) throw UsageError("export needs --csv DIR");
  a.rest();
  const McapFile f = read_mcap(file);
  fs::create_directories(dir);
  int written = 0;
  for (const auto& [id, ch] : f.channels) {
    const auto sc = f.schemas.find(ch.schema_id);
    const TypeInfo* t = sc == f.schemas.end() ? nullptr : find_type_by_ros_name(sc->second.name);
    if (!t || ch.message_encoding != "cdr") {
      std::fprintf(stderr, "lfc-topic: skipping %s: schema %s / encoding %s not known\n", ch.topic.c_str(),
                   sc == f.schemas.end() ? "(none)" : sc->second.name.c_str(), ch.message_encoding.c_str());
      continue;
    }
    OwnedSample s(*t);
    std::vector<std::string> columns;
    std::set<std::string> seen;
    std::vector<std::pair<std::uint64_t, std::map<std::string, std::string>>> rows;
    std::uint64_t bad = 0;
    for (const auto& m : f.messages) {
      if (m.channel_id != id) continue;
      if (!s.deserialize(m.data.data(), m.data.size())) {
        ++bad;
        continue;
      }
      std::vector<std::pair<std::string, std::string>> kv;
      t->flatten(s.get(), kv);
      std::map<std::string, std::string> row;
      for (auto& [k, v] : kv) {
        if (seen.insert(k).second) columns.push_back(k);
        row[k] = v;
      }
      rows.emplace_back(m.log_time_ns, std::move(row));
    }
    const fs::path path = fs::path(dir) / (sanitize(ch.topic) + ".csv");
    std::ofstream csv(path);
    if (!csv) throw std::runtime_error(path.string() + ": cannot write");
    csv << "log_time_ns";
    for (const auto& col : columns) csv << ',' << col;
    csv << '\n';
    for (const auto& [t_ns, row] : rows) {
      csv << t_ns;
      for (const auto& col : columns) {
        const auto it = row.find(col);
        csv << ',' << (it == row.end() ? std::string() : it->second);
      }
      csv << '\n';
    }
    std::fprintf(stderr, "%s: %zu rows%s -> %s\n", ch.topic.c_str(), rows.size(),
                 bad ? (" (" + std::to_string(bad) + " undecodable skipped)").c_str() : "", path.string().c_str());
    ++written;
  }
  return written > 0 ? kOk : kFailed;
}

int run(int argc, char** argv) {
  if (argc < 2) {
    std::fputs(kUsageText, stderr);
    return kUsage;
  }
  CLI::App app("inspect, publish to and record the lfc DDS topics", "lfc-topic");
  lfc::cli::configure(app);
  app.fallthrough();  // --config, --domain and --qos may come after the command too
  app.require_subcommand(0, 1);
  app.add_option("--config");
  app.add_option("--domain");
  app.add_option("--qos");
  struct Sub {
    CLI::App* app;
    std::vector<std::string> words;
  };
  std::map<std::string, Sub> subs;
  const auto sub = [&](const char* name, std::initializer_list<const char*> options) -> CLI::App& {
    Sub& s = subs[name];
    s.app = app.add_subcommand(name);
    s.app->add_option("words", s.words);
    for (const char* o : options) s.app->add_option(o);
    return *s.app;
  };
  sub("list", {"--duration"});
  sub("echo", {"--count", "--type", "--timeout"}).add_flag("--json");
  sub("hz", {"--duration", "--window", "--type", "--timeout"});
  CLI::App& pub = sub("pub", {"--command", "--yaw-deg", "--rate", "--count", "--frame-id", "--timeout", "--type",
                              "--seed", "--wait-subscribers", "--qos-class"});
  pub.add_option("--pose")->type_size(3);
  pub.add_flag("--example");
  add_command_options(pub);
  sub("command", {"--timeout", "--ack-timeout"});
  sub("record", {"--out", "--duration", "--count", "--discover"});
  sub("export", {"--csv"});
  sub("types", {});
  const lfc::cli::Parsed parsed = lfc::cli::parse(app, argc, argv);
  if (parsed.help) {
    std::fputs(kUsageText, stdout);
    return kOk;
  }
  check_parsed(parsed, app);
  Args a(app, app, {});
  Context c;
  if (auto cfg = a.option("--config", 1)) {
    const auto root = lfc::config::Section::load_file((*cfg)[0]);
    if (!root.has("dds")) throw lfc::config::ConfigError((*cfg)[0] + ": no dds: section");
    c.cfg = DdsConfig::from_section(root.section("dds"));
  }
  if (auto d = a.option("--domain", 1)) c.cfg.domain_id = static_cast<int>(Args::parse_number("--domain", (*d)[0], 0, 232));
  if (auto q = a.option("--qos", 1)) c.cfg.qos_file = (*q)[0];
  // A word before the command is taken for the command, as it always was.
  for (const auto& w : app.remaining(false)) {
    if (w.rfind("--", 0) != 0) throw UsageError("unknown command " + w);
  }
  const auto ran = app.get_subcommands();
  if (ran.empty()) throw UsageError("missing COMMAND");
  const std::string cmd = ran.front()->get_name();
  Args s(app, *ran.front(), subs.at(cmd).words);
  if (cmd == "list") return cmd_list(c, s);
  if (cmd == "echo") return cmd_echo(c, s);
  if (cmd == "hz") return cmd_hz(c, s);
  if (cmd == "pub") return cmd_pub(c, s);
  if (cmd == "command") return cmd_command(c, s);
  if (cmd == "record") return cmd_record(c, s);
  if (cmd == "export") return cmd_export(s);
  return cmd_types();
}

}  // namespace

#if defined(__SANITIZE_ADDRESS__)
// Debian's libfastrtps 2.9.1 deletes RTPSReaders with a mismatched sized delete (see
// tests/dds/asan_options.cpp); only that ASan check is off in sanitizer builds.
extern "C" const char* __asan_default_options() { return "new_delete_type_mismatch=0"; }
#endif

int main(int argc, char** argv) {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  try {
    return run(argc, argv);
  } catch (const UsageError& e) {
    std::fprintf(stderr, "lfc-topic: %s\n%s", e.what(), kUsageText);
    return kUsage;
  } catch (const lfc::config::ConfigError& e) {
    std::fprintf(stderr, "lfc-topic: %s\n", e.what());
    return kUsage;
  } catch (const ToolError& e) {
    std::fprintf(stderr, "lfc-topic: %s\n", e.what());
    return kDds;
  } catch (const DdsError& e) {
    std::fprintf(stderr, "lfc-topic: %s\n", e.what());
    return kDds;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "lfc-topic: %s\n", e.what());
    return kFailed;
  }
}
