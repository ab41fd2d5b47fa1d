// lfc-topic: inspect, publish to and record the lfc DDS topics (and any ROS 2 / DDS publisher
// using the same types). Domain and QoS come from the daemon's configuration (--config, its
// `dds:` section) or --domain / --qos; DDS Security from dds.security.enclave or --enclave.
//
// Exit codes: 0 ok; 1 command failed (rejected command, no samples); 2 usage or configuration
// error, or a refused enclave; 3 DDS error (unknown topic, type mismatch, QoS incompatibility).
#include "topic.hpp"

#include <csignal>
#include <cstdio>

namespace {

using namespace lfc::topic;

void on_signal(int) { g_stop = true; }

const char* kUsageText = R"(usage: lfc-topic [--config FILE] [--domain N] [--qos FILE] [--enclave DIR] COMMAND ...
  list [--duration S]                      topics and types on the domain, publisher/subscriber counts
  echo TOPIC [--json] [--count N] [--type T] [--timeout S]
                                           one line per sample; --json with the IDL's field names
  hz TOPIC [--duration S] [--window S] [--type T] [--timeout S]
                                           rate, min/max interval, jitter (printed every second)
  pub TOPIC --pose X Y Z [--yaw-deg D] [--rate HZ] [--count N] [--frame-id F]
            [--wait-subscribers N [--timeout S]]
                                           test pose (geometry_msgs/msg/PoseStamped, stamped now)
  pub TOPIC --command KIND [--altitude M] [--trajectory NAME] [--target X Y Z] [--speed MPS]
            [--duration S] [--request-id N] [--client-id N] [--ack-timeout S]
                                           one lfc_msgs/msg/Command; waits for its CommandAck
            KIND: arm disarm takeoff land start_trajectory stop_trajectory kill
            (default ids: request ids one up per command, client id random per process)
  pub TOPIC --fleet-command KIND [--vehicles A,B,...] [--start-in S] [--wait-subscribers N] (and the
            options of --command)          one lfc_msgs/msg/FleetCommand on the fleet's topic
                                           (rt/fleet/command): every vehicle named (none: all);
                                           start_time = now + S (start_trajectory); waits for
                                           N subscribers (default: the vehicles named, else 1)
                                           and for each named vehicle's ack on rt/NAME/lfc/command_ack
  command TOPIC [--ack-timeout S] [--timeout S]
                                           a session: one command per stdin line (KIND and the
                                           options of pub --command), one ack line printed each
  pub TOPIC --type T --example [--seed N] [--rate HZ] [--count N] [--qos-class stream|state|command]
            [--wait-subscribers N]         deterministic sample of any known type
  record --out FILE.mcap [TOPICS...] [--duration S] [--count N] [--discover S]
                                           MCAP in rosbag2's ros2 profile (ROS names, QoS, zstd
                                           chunks, indexes); each topic from its writer's
                                           appearance; none named: every known one that appears
  export FILE.mcap --csv DIR               one CSV per topic, columns named by IDL field paths,
                                           and metadata.json (recordings and lfcd's onboard logs)
  types                                    every known type (ROS name, DDS name)
common: --config FILE reads the daemon YAML's dds: section (domain_id, qos_file, topic_prefix,
        security.enclave) and fleet.name (a fleet vehicle's topics: rt/<name>/lfc/...);
        --enclave DIR joins with that DDS Security enclave (lfc-keystore)
)";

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
  app.add_option("--enclave");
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
  CLI::App& pub = sub("pub", {"--command", "--fleet-command", "--vehicles", "--start-in", "--yaw-deg", "--rate", "--count", "--frame-id", "--timeout", "--type",
                              "--seed", "--wait-subscribers", "--qos-class"});
  pub.add_option("--pose")->type_size(3);
  pub.add_flag("--example");
  add_command_options(pub);
  sub("command", {"--timeout", "--ack-timeout"});
  sub("record", {"--out", "--duration", "--count", "--discover"});
  sub("export", {"--csv"});
  sub("types", {});
  const lfc::cli::Parsed parsed = lfc::cli::parse(app, argc, argv);
  if (parsed.version) return 0;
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
    // A fleet vehicle's file: its topics are under its name, as lfcd puts them.
    if (root.has("fleet")) {
      const std::string name = root.section("fleet").text("name", "");
      if (!name.empty()) c.cfg.put_under_vehicle(root, name);
    }
  }
  if (auto d = a.option("--domain", 1)) c.cfg.domain_id = static_cast<int>(Args::parse_number("--domain", (*d)[0], 0, 232));
  if (auto q = a.option("--qos", 1)) c.cfg.qos_file = (*q)[0];
  if (auto e = a.option("--enclave", 1)) c.cfg.enclave = lfc::dds::load_enclave((*e)[0]).dir;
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
  } catch (const lfc::dds::SecurityError& e) {
    std::fprintf(stderr, "lfc-topic: DDS Security refused: %s\n", e.what());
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
