// lfc-topic types, list: the known types; the topics on the domain.
#include "topic.hpp"

namespace lfc::topic {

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

}  // namespace lfc::topic
