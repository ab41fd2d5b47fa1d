// lfc-topic pub --command and command: commands with their acks.
#include "topic.hpp"

#include <sys/random.h>

#include <algorithm>

namespace lfc::topic {

namespace {

/// This process's client id for the daemon's replay guard: random, so two sessions never share
/// one (the daemon wants each client's request ids to increase).
std::uint64_t session_client_id() {
  static const std::uint64_t id = [] {
    std::uint64_t v = 0;
    while (v == 0) {
      if (::getrandom(&v, sizeof v, 0) != static_cast<ssize_t>(sizeof v)) v = static_cast<std::uint64_t>(lfc::mono_now_ns());
    }
    return v;
  }();
  return id;
}

/// Default request ids: from a clock-derived start, one up per command of this process, so a
/// session's ids increase as the replay guard requires.
std::uint32_t next_request_id() {
  static std::uint32_t next = static_cast<std::uint32_t>(lfc::mono_now_ns() % 1000000000) + 1;
  return next++;
}

}  // namespace

/// The request `kind_text` plus the command options in `a` (--altitude, --trajectory, --target,
/// --speed, --duration, --request-id, --client-id) describe. Throws UsageError on a bad value.
command::CommandRequest parse_command_request(Args& a, const std::string& kind_text) {
  command::CommandRequest r;
  r.kind = command::command_kind_from_string(kind_text);
  if (r.kind == command::CommandKind::Unknown) {
    // A number sends that raw kind (to test the daemon's rejection of unknown kinds).
    r.raw_kind = static_cast<std::uint8_t>(Args::parse_number("command kind", kind_text, 0, 255));
  } else {
    r.raw_kind = static_cast<std::uint8_t>(r.kind);
  }
  r.altitude_m = a.number("--altitude", 1.0, -1e6, 1e6);
  r.trajectory.assign(a.text("--trajectory", ""));
  if (auto t = a.option("--target", 3)) {
    for (std::size_t i = 0; i < 3; ++i) r.target_W_m[i] = Args::parse_number("--target", (*t)[i], -1e6, 1e6);
  }
  r.speed_mps = a.number("--speed", 0.5, -1e6, 1e6);
  r.duration_s = a.number("--duration", 0, -1e6, 1e6);
  if (auto id = a.option("--request-id", 1)) {
    r.request_id = static_cast<std::uint32_t>(Args::parse_number("--request-id", (*id)[0], 0, 4294967295.0));
  } else {
    r.request_id = next_request_id();
  }
  if (auto id = a.option("--client-id", 1)) {
    r.client_id = static_cast<std::uint64_t>(Args::parse_number("--client-id", (*id)[0], 1, 9007199254740992.0));
  } else {
    r.client_id = session_client_id();
  }
  return r;
}

/// A command topic's acks: `P/command` is answered on `P/command_ack` (a fleet vehicle's
/// rt/NAME/lfc/command too); any other name on the configured ack topic.
std::string ack_topic_of(const Context& c, const std::string& topic) {
  const std::string suffix = "/command";
  if (topic.size() > suffix.size() && topic.compare(topic.size() - suffix.size(), suffix.size(), suffix) == 0) {
    return topic + "_ack";
  }
  return c.cfg.topics.command_ack;
}

/// Transient local: an ack the daemon wrote before its writer matched this reader still arrives.
fdds::DataReaderQos transient_ack_qos(Context& c) {
  fdds::DataReaderQos q = c.participant->reader_qos(QosClass::Command);
  q.durability().kind = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
  return q;
}

/// The command writer and the ack reader of one participant: `pub --command` sends one request
/// through it, `command` a whole session's.
class CommandChannel {
 public:
  CommandChannel(Context& c, const std::string& topic)
      : topic_(topic),
        ack_topic_(ack_topic_of(c, topic)),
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

  /// Sends `r`, then (ack_timeout_s > 0) waits for its command::CommandAck, re-sending every 300 ms with
  /// the same request_id (the daemon de-duplicates): a reliable sample written while the reader
  /// was still matching this writer can be lost. Prints "sent ..." and "ack request_id N:
  /// accepted|rejected: REASON" (or a timeout line on stderr). kOk when accepted (or no ack
  /// wanted), kFailed when rejected or no ack came.
  int send(const command::CommandRequest& r, double ack_timeout_s) {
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
        // Acks of every client arrive (transient local: earlier ones too); ours carry our ids.
        if (ack.request_id() != r.request_id || ack.client_id() != r.client_id) continue;
        // The daemon's reasons may carry their own "rejected: " prefix; print it once.
        std::string reason = ack.reason().to_string();
        if (reason.rfind("rejected: ", 0) == 0) reason.erase(0, 10);
        std::printf("ack request_id %u: %s%s%s\n", ack.request_id(), ack.accepted() ? "accepted" : "rejected",
                    ack.accepted() ? "" : ": ", reason.c_str());
        std::fflush(stdout);
        return ack.accepted() ? kOk : kFailed;
      }
      if (lfc::mono_now_ns() >= resend_at) {
        // The same request_id (the daemon's de-duplication), stamped anew: a resend long after
        // the first must still fall inside the daemon's stamp window.
        m.stamp(to_time_msg(lfc::realtime_now_ns()));
        writer_.write(m);
        resend_at += 300'000'000;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    std::printf("ack request_id %u: timeout: no command::CommandAck on %s within %s s\n", r.request_id, ack_topic_.c_str(),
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

/// `pub TOPIC --fleet-command KIND`: one FleetCommand to the vehicles named (--vehicles a,b; none:
/// every vehicle), start_time now + --start-in S; re-sent every 300 ms (same ids: each vehicle
/// de-duplicates) until every named vehicle has acked on rt/NAME/lfc/command_ack. kOk when all
/// named vehicles accepted (with no names: once sent to --wait-subscribers readers).
int pub_fleet_command(Context& c, Args& a, const std::string& topic, const std::string& kind_text) {
  const command::CommandRequest r = parse_command_request(a, kind_text);
  std::vector<std::string> names;
  {
    std::stringstream list(a.text("--vehicles", ""));
    std::string n;
    while (std::getline(list, n, ',')) {
      if (!n.empty()) names.push_back(n);
    }
  }
  if (names.size() > 16) throw UsageError("--vehicles: at most 16 names");
  const double start_in = a.number("--start-in", r.kind == command::CommandKind::StartTrajectory ? 3.0 : 0.0, 0, 3600);
  const auto subs = static_cast<int>(a.number("--wait-subscribers", names.empty() ? 1.0 : static_cast<double>(names.size()), 1, 100));
  const double ack_timeout = a.number("--ack-timeout", 5.0, 0, 3600);
  const double match_timeout = a.number("--timeout", 10.0, 0.1, 3600);
  a.rest();
  c.start();
  Writer<lfc_msgs::msg::FleetCommandPubSubType> writer(*c.participant, topic, QosClass::Command);
  const fdds::DataReaderQos ack_qos = transient_ack_qos(c);
  std::vector<std::unique_ptr<Reader<lfc_msgs::msg::CommandAckPubSubType>>> acks;
  for (const std::string& n : names) {
    acks.push_back(std::make_unique<Reader<lfc_msgs::msg::CommandAckPubSubType>>(*c.participant,
                                                                                 "rt/" + n + "/lfc/command_ack",
                                                                                 QosClass::Command, &ack_qos));
  }
  if (!wait_matched(writer.status(), subs, match_timeout)) {
    check_qos(writer.status(), topic);
    throw ToolError("fewer than " + std::to_string(subs) + " subscribers on " + topic + " within " +
                    Args::fmt(match_timeout) + " s: are the vehicles' daemons running?");
  }
  // The named vehicles' ack writers: matched by now in a healthy fleet; a name nobody answers to
  // (a typo) must not hold the command back for long.
  for (auto& ar : acks) (void)wait_matched(ar->status(), 1, std::min(match_timeout, 2.0));
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  lfc_msgs::msg::FleetCommand m;
  to_msg(r, m.command());
  const std::int64_t start_ns =
      r.kind == command::CommandKind::StartTrajectory ? lfc::realtime_now_ns() + static_cast<std::int64_t>(start_in * 1e9) : 0;
  m.start_time(to_time_msg(start_ns));
  for (const std::string& n : names) m.vehicles().push_back(n);
  if (!writer.write(m)) throw ToolError("writing the fleet command on " + topic + " failed");
  std::printf("sent fleet %s (kind %u) request_id %u on %s to %s, start_time %.3f\n",
              std::string(to_string(r.kind)).c_str(), static_cast<unsigned>(r.raw_kind), r.request_id, topic.c_str(),
              names.empty() ? "every vehicle" : a.text("--vehicles", "").c_str(), static_cast<double>(start_ns) * 1e-9);
  std::fflush(stdout);
  if (names.empty() || ack_timeout <= 0) {
    std::this_thread::sleep_for(std::chrono::milliseconds(300));  // let the reliable writer deliver
    return kOk;
  }
  std::vector<int> answered(names.size(), 0);  // 0 none, 1 accepted, 2 rejected
  std::size_t open = names.size();
  const std::int64_t until = lfc::mono_now_ns() + static_cast<std::int64_t>(ack_timeout * 1e9);
  std::int64_t resend_at = lfc::mono_now_ns() + 300'000'000;
  lfc_msgs::msg::CommandAck ack;
  fdds::SampleInfo info;
  while (!g_stop && open > 0 && lfc::mono_now_ns() < until) {
    for (std::size_t i = 0; i < acks.size(); ++i) {
      while (acks[i]->take(ack, info)) {
        if (ack.request_id() != r.request_id || ack.client_id() != r.client_id || answered[i] != 0) continue;
        answered[i] = ack.accepted() ? 1 : 2;
        --open;
        std::string reason = ack.reason().to_string();
        if (reason.rfind("rejected: ", 0) == 0) reason.erase(0, 10);
        std::printf("ack %s request_id %u: %s%s%s\n", names[i].c_str(), ack.request_id(),
                    ack.accepted() ? "accepted" : "rejected", ack.accepted() ? "" : ": ", reason.c_str());
        std::fflush(stdout);
      }
    }
    if (lfc::mono_now_ns() >= resend_at) {
      m.command().stamp(to_time_msg(lfc::realtime_now_ns()));
      writer.write(m);
      resend_at += 300'000'000;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  int status = kOk;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (answered[i] == 0) {
      std::printf("ack %s request_id %u: timeout: no CommandAck within %s s\n", names[i].c_str(), r.request_id,
                  Args::fmt(ack_timeout).c_str());
    }
    if (answered[i] != 1) status = kFailed;
  }
  std::fflush(stdout);
  return status;
}

int pub_command(Context& c, Args& a, const std::string& topic, const std::string& kind_text) {
  const command::CommandRequest r = parse_command_request(a, kind_text);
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
  std::printf("ready (%s)\n", c.participant->security_summary().c_str());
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
      const command::CommandRequest r = parse_command_request(la, kind);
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

}  // namespace lfc::topic
