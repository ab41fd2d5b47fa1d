#include "flight.hpp"

#include "lfc/common/config.hpp"

#include <yaml-cpp/yaml.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace lfc::bench {

namespace {

YAML::Node load_yaml(const std::string& path, const char* what) {
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(std::string(what) + " " + path + ": " + e.what());
  }
}

std::string text_of(const YAML::Node& node, const std::string& file, const std::string& key) {
  if (!node || !node.IsScalar() || node.as<std::string>().empty()) {
    throw std::runtime_error(file + ": " + key + ": missing or not a text (the flying stage B needs it)");
  }
  return node.as<std::string>();
}

void write_yaml(const YAML::Node& doc, const std::string& path, const std::string& origin) {
  std::ofstream f(path);
  f << "# lfc-bench: derived from " << origin << " for the flying stage B (src/bench/flight.hpp)\n" << doc << "\n";
  if (!f) throw std::runtime_error(path + ": cannot write");
}

std::string read_all(const std::string& path) {
  std::ifstream f(path);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

}  // namespace

FlightConfigs write_flight_configs(const FlightSetup& setup) {
  YAML::Node lfcd = load_yaml(setup.daemon_config, "lfcd config");
  YAML::Node sim = load_yaml(setup.vehicle_config, "vehicle config");
  FlightConfigs out;
  out.mission = text_of(lfcd["mission"], setup.daemon_config, "mission");
  // Both files move to the temporary folder: the mission becomes the file it names from here.
  const std::string mission_file =
      config::resolve_named_file(out.mission, "sim-scenarios", setup.daemon_config, "mission");
  if (!lfcd["dds"] || !lfcd["dds"].IsMap()) throw std::runtime_error(setup.daemon_config + ": dds: missing");
  if (!lfcd["can"] || !lfcd["can"].IsMap()) throw std::runtime_error(setup.daemon_config + ": can: missing");
  (void)text_of(lfcd["can"]["interface"], setup.daemon_config, "can.interface");
  const YAML::Node topics = lfcd["dds"]["topics"];
  out.command_topic = topics && topics["command"] ? topics["command"].as<std::string>() : "rt/lfc/command";

  lfcd["mission"] = mission_file;
  lfcd["mission_duration_s"] = std::ceil(setup.mission_s);
  if (!lfcd["logging"] || !lfcd["logging"].IsMap()) lfcd["logging"] = YAML::Node(YAML::NodeType::Map);
  lfcd["logging"]["folder"] = setup.tmpdir + "/flight_logs";

  sim["scenario"] = mission_file;
  const YAML::Node own_security = sim["dds"] && sim["dds"]["security"] ? YAML::Clone(sim["dds"]["security"]) : YAML::Node();
  sim["dds"] = YAML::Clone(lfcd["dds"]);
  if (own_security) {
    sim["dds"]["security"] = own_security;
  } else {
    sim["dds"].remove("security");
  }
  if (!sim["can"] || !sim["can"].IsMap()) throw std::runtime_error(setup.vehicle_config + ": can: missing");
  for (const char* key : {"interface", "mcast_interface", "mcast_ttl"}) {
    if (lfcd["can"][key]) sim["can"][key] = YAML::Clone(lfcd["can"][key]);
  }
  if (!sim["mocap"] || !sim["mocap"].IsMap()) sim["mocap"] = YAML::Node(YAML::NodeType::Map);
  sim["mocap"]["latency_ms"] = 0;

  out.lfcd_yaml = setup.tmpdir + "/lfcd.yaml";
  out.sim_yaml = setup.tmpdir + "/sim.yaml";
  write_yaml(lfcd, out.lfcd_yaml, setup.daemon_config);
  write_yaml(sim, out.sim_yaml, setup.vehicle_config);
  return out;
}

std::string line_with(const std::string& path, const std::string& needle) {
  std::ifstream f(path);
  std::string line;
  while (std::getline(f, line)) {
    if (line.find(needle) != std::string::npos) return line;
  }
  return "";
}

std::size_t lines_with(const std::string& path, const std::string& needle) {
  std::ifstream f(path);
  std::size_t n = 0;
  for (std::string line; std::getline(f, line);) n += line.find(needle) != std::string::npos ? 1 : 0;
  return n;
}

CommandSession::CommandSession(const std::string& topic_tool, const FlightConfigs& configs, const std::string& tmpdir)
    : out_file_(tmpdir + "/commands.out") {
  ChildOptions o;
  o.stdin_pipe = true;
  o.stdout_file = out_file_;
  o.stderr_to_file = true;
  child_ = std::make_unique<Child>(std::vector<std::string>{topic_tool, "--config", configs.lfcd_yaml, "command",
                                                            configs.command_topic, "--ack-timeout", "10", "--timeout", "30"},
                                   o);
  for (int waited = 0; line_with(out_file_, "ready").rfind("ready", 0) != 0; waited += 100) {
    if (waited > 30000 || child_->wait_for(0)) {
      throw std::runtime_error("the command session (" + topic_tool + " command " + configs.command_topic +
                               ") was not ready within 30 s:\n" + read_all(out_file_));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
}

bool CommandSession::command(const std::string& kind_and_options, int timeout_ms, std::string& reply) {
  const unsigned id = ++request_;
  ++lines_;
  if (!child_->send(kind_and_options + " --request-id " + std::to_string(id) + "\n")) {
    reply = "the command session has ended";
    return false;
  }
  const std::string ack = "ack request_id " + std::to_string(id) + ": ";
  const std::string bad_line = "error: line " + std::to_string(lines_) + ":";
  for (int waited = 0; waited <= timeout_ms; waited += 100) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    const std::string text = read_all(out_file_);
    for (const std::string& needle : {ack, bad_line}) {
      const auto at = text.find(needle);
      if (at == std::string::npos) continue;
      reply = text.substr(at, text.find('\n', at) - at);
      return reply.rfind(ack + "accepted", 0) == 0;
    }
  }
  reply = "no ack within " + std::to_string(timeout_ms) + " ms";
  return false;
}

}  // namespace lfc::bench
