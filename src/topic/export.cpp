// lfc-topic export: one CSV per topic of an MCAP file (a recording or an onboard flight log:
// stored or zstd chunks alike), and the file's Metadata records as metadata.json.
#include "lfc/common/json.hpp"
#include "topic.hpp"

namespace lfc::topic {

int cmd_export(Args& a) {
  const std::string file = a.pop_front("FILE.mcap");
  const std::string dir = a.text("--csv", "");
  if (dir.empty()) throw UsageError("export needs --csv DIR");
  a.rest();
  const mcap::File f = mcap::read(file);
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
    // "/lfc/odom" (ROS name, as recorded now) and "rt/lfc/odom" (older files) -> lfc_odom.csv
    std::string name = ch.topic;
    if (name.rfind("rt/", 0) == 0) name = name.substr(3);
    if (name.rfind('/', 0) == 0) name = name.substr(1);
    const fs::path path = fs::path(dir) / (sanitize(name) + ".csv");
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
  if (!f.metadata.empty()) {
    json::Json doc = json::Json::object();
    for (const auto& m : f.metadata) {
      json::Json entries = json::Json::object();
      for (const auto& [k, v] : m.entries) entries[k] = v;
      doc[m.name] = entries;
    }
    const fs::path path = fs::path(dir) / "metadata.json";
    std::ofstream out(path);
    out << json::dump(doc, 2) << '\n';
    if (!out) throw std::runtime_error(path.string() + ": cannot write");
    std::fprintf(stderr, "metadata: %zu record(s) -> %s\n", f.metadata.size(), path.string().c_str());
  }
  return written > 0 ? kOk : kFailed;
}

}  // namespace lfc::topic
