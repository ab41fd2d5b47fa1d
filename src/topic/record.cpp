// lfc-topic record: MCAP with CDR payloads and ros2idl schemas.
#include "topic.hpp"

namespace lfc::topic {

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

}  // namespace lfc::topic
