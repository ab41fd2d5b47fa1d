#pragma once
// lfc-topic's shared parts: exit codes, errors, the argument reader every subcommand uses, the
// DDS context, and the helpers of more than one subcommand. One file per subcommand
// (list.cpp, echo.cpp, hz.cpp, pub.cpp, command.cpp, record.cpp, export.cpp); main.cpp parses
// the command line and dispatches.

#include "lfc/common/cli.hpp"
#include "lfc/common/clock.hpp"
#include "lfc/dds/config.hpp"
#include "lfc/dds/conversions.hpp"
#include "lfc/dds/entities.hpp"
#include "lfc/mcap/mcap.hpp"
#include "lfc/mcap/ros2.hpp"
#include "lfc/dds/security.hpp"
#include "lfc/topic/type_registry.hpp"

#include "geometry_msgs/msg/PoseStampedPubSubTypes.h"
#include "lfc_msgs/msg/CommandAckPubSubTypes.h"
#include "lfc_msgs/msg/CommandPubSubTypes.h"
#include "lfc_msgs/msg/FleetCommandPubSubTypes.h"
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

namespace lfc::topic {

using namespace lfc::dds;
using namespace lfc::dds::tool;
namespace fs = std::filesystem;

/// Set by SIGINT / SIGTERM: every loop ends at its next check.
inline std::atomic<bool> g_stop{false};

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

struct Context {
  DdsConfig cfg = DdsConfig::defaults();
  Discovery discovery;
  std::unique_ptr<Participant> participant;
  void start() { participant = std::make_unique<Participant>(cfg.domain_id, cfg.qos_file, &discovery, cfg.enclave); }
};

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

// --- helpers of more than one subcommand (common.cpp) ------------------------------------------

/// The options of one command request (pub --command, and each line of a command session).
void add_command_options(CLI::App& app);
/// Throws UsageError for what CLI11 refused, worded as lfc-topic always worded it.
void check_parsed(const lfc::cli::Parsed& p, const CLI::App& app);
std::string known_topics_text(const Discovery& d);
/// Finds the type of `topic`: from a discovered writer (waiting up to timeout_s), checked
/// against --type when both are known.
const TypeInfo& resolve_type(Context& c, const std::string& topic, const std::string& type_arg, double timeout_s,
                             TopicSummary& summary);
/// A reader QoS that matches what the topic's writers offer (like ros2 topic echo does).
fdds::DataReaderQos adapted_reader_qos(const Participant& p, const TopicSummary& s);
void check_qos(const MatchStatus& st, const std::string& topic);
/// Resolves the topic's type (resolve_type) and opens a reader matching its writers' QoS.
std::unique_ptr<GenericReader> open_reader(Context& c, const std::string& topic, const std::string& type_arg,
                                           double timeout_s);
bool wait_any(fdds::WaitSet& ws, double timeout_s);

/// What echo and hz start with: the last options (--type, --timeout; then no more arguments),
/// the participant, a reader matching the topic's writers and a WaitSet on it.
struct Subscription {
  Subscription(Context& c, const std::string& topic, Args& a);
  /// Waits up to timeout_s for samples (reporting a QoS mismatch first); false when none came.
  bool wait(double timeout_s);
  std::string topic;
  std::unique_ptr<GenericReader> reader;
  fdds::WaitSet ws;
};
/// Waits for `count` matched endpoints; returns early (false) on a QoS incompatibility.
bool wait_matched(const MatchStatus& st, int count, double timeout_s);
QosClass qos_for_topic(const Context& c, const std::string& topic, const std::string& explicit_class);
void sleep_until_ns(std::int64_t t);
/// A topic name as a file name.
std::string sanitize(const std::string& topic);

// --- the subcommands ---------------------------------------------------------------------------

int cmd_types();                                   // list.cpp
int cmd_list(Context& c, Args& a);                 // list.cpp
int cmd_echo(Context& c, Args& a);                 // echo.cpp
int cmd_hz(Context& c, Args& a);                   // hz.cpp
int cmd_pub(Context& c, Args& a);                  // pub.cpp
int pub_command(Context& c, Args& a, const std::string& topic, const std::string& kind_text);  // command.cpp
int pub_fleet_command(Context& c, Args& a, const std::string& topic, const std::string& kind_text);  // command.cpp
int cmd_command(Context& c, Args& a);              // command.cpp
int cmd_record(Context& c, Args& a);               // record.cpp
int cmd_export(Args& a);                           // export.cpp

}  // namespace lfc::topic
