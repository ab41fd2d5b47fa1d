#include "report.hpp"

#include <cstdio>
#include <sstream>

namespace lfc::bench {

namespace {

std::string num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}
template <class T>
std::string opt(const std::optional<T>& v) {
  if (!v) return "null";
  if constexpr (std::is_same_v<T, bool>) {
    return *v ? "true" : "false";
  } else {
    return num(static_cast<double>(*v));
  }
}
std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    if (static_cast<unsigned char>(c) < 0x20) {
      out += ' ';
      continue;
    }
    out += c;
  }
  return out + "\"";
}
std::string json_percentiles(const Percentiles& p) {
  std::ostringstream o;
  o << "{\"count\": " << p.count << ", \"overflows\": " << p.overflows << ", \"p50_us\": " << num(p.p50_us)
    << ", \"p99_us\": " << num(p.p99_us) << ", \"p999_us\": " << num(p.p999_us) << ", \"max_us\": " << num(p.max_us)
    << ", \"mean_us\": " << num(p.mean_us) << "}";
  return o.str();
}
std::optional<double> ratio(double num_v, double den_v) {
  if (den_v <= 0.0) return std::nullopt;
  return num_v / den_v;
}
std::string row(const std::string& name, const Percentiles& p) {
  char buf[200];
  std::snprintf(buf, sizeof buf, "%-44s %8llu %9.0f %9.0f %9.0f %9.0f\n", name.c_str(),
                static_cast<unsigned long long>(p.count), p.p50_us, p.p99_us, p.p999_us, p.max_us);
  return buf;
}

}  // namespace

std::optional<double> loop_ratio(const LoopResult& l) {
  if (l.wakeup.count == 0 || l.cyclictest.count == 0) return std::nullopt;
  return ratio(l.wakeup.p99_us, l.cyclictest.p99_us);
}

std::optional<double> e2e_ratio(const Results& r) {
  if (!r.e2e || r.e2e->count == 0 || r.dds_hop.count == 0) return std::nullopt;
  return ratio(r.e2e->p99_us, r.dds_hop.p99_us);
}

void evaluate_goals(Results& r) {
  r.goals.clear();
  const auto le = [](std::optional<double> v, double limit) -> std::optional<bool> {
    if (!v) return std::nullopt;
    return *v <= limit;
  };
  const auto e2e = e2e_ratio(r);
  r.goals.push_back({"e2e_p99_over_dds_p99", "<= 1.25", e2e, le(e2e, 1.25)});
  for (const LoopResult& l : r.loops) {
    const auto v = loop_ratio(l);
    r.goals.push_back({"wakeup_p99_over_cyclictest_p99." + l.name, "<= 1.1", v, le(v, 1.1)});
  }
  r.goals.push_back({"daemon_cpu_percent_of_one_core", "<= 5", r.daemon_cpu_percent, le(r.daemon_cpu_percent, 5.0)});
  r.goals.push_back({"daemon_rss_mib", "<= 50", r.daemon_rss_mib, le(r.daemon_rss_mib, 50.0)});
  std::optional<double> violations;
  if (r.daemon_alloc_violations) violations = static_cast<double>(*r.daemon_alloc_violations);
  r.goals.push_back({"daemon_rt_alloc_violations", "== 0", violations, le(violations, 0.0)});
}

std::string format_table(const Results& r) {
  std::ostringstream o;
  o << "lfc-bench: " << r.cpus << " CPUs, kernel " << r.kernel << ", " << (r.load ? "stress-ng load" : "no load")
    << ", " << num(r.duration_s) << " s in " << r.rounds << " rounds of " << r.slices_per_round << " x " << r.slice_ms << " ms slices\n";
  o << "CAN stage: " << r.can_backend << (r.can_backend_note.empty() ? "" : ": " + r.can_backend_note) << "\n\n";
  char head[200];
  std::snprintf(head, sizeof head, "%-44s %8s %9s %9s %9s %9s\n", "stage (us)", "count", "p50", "p99", "p99.9", "max");
  o << head;
  o << row("dds_hop (publisher process -> take)", r.dds_hop);
  if (r.e2e) {
    o << row("e2e (publish -> CAN receive)", *r.e2e);
    for (const auto& [name, p] : r.e2e_stages) o << row("  " + name, p);
  } else {
    o << "e2e                                           not run: " << r.daemon_note << "\n";
  }
  for (const LoopResult& l : r.loops) {
    const std::string tag = l.name + " p" + std::to_string(l.priority) + " " + std::to_string(l.interval_us) + "us";
    o << row("wakeup " + tag + (l.got_fifo ? "" : " (NO FIFO)"), l.wakeup);
    o << row("cyclictest " + tag, l.cyclictest);
  }
  o << "\ngoals (information, the benchmark never fails on them):\n";
  for (const Goal& g : r.goals) {
    char buf[200];
    std::snprintf(buf, sizeof buf, "  %-48s %-8s %10s  %s\n", g.name.c_str(), g.limit.c_str(),
                  g.value ? num(*g.value).c_str() : "-", !g.pass ? "not measured" : (*g.pass ? "pass" : "FAIL"));
    o << buf;
  }
  o << "bench RT loop allocations while armed: " << r.bench_rt_alloc_violations << "\n";
  return o.str();
}

std::string format_json(const Results& r) {
  std::ostringstream o;
  o << "{\n  \"tool\": \"lfc-bench\",\n";
  o << "  \"machine\": {\"cpus\": " << r.cpus << ", \"kernel\": " << quoted(r.kernel)
    << ", \"load\": " << (r.load ? "true" : "false") << ", \"duration_s\": " << num(r.duration_s)
    << ", \"slice_ms\": " << r.slice_ms << ", \"rounds\": " << r.rounds << ", \"slices_per_round\": " << r.slices_per_round << ", \"can_backend\": " << quoted(r.can_backend)
    << ", \"can_backend_note\": " << quoted(r.can_backend_note)
    << "},\n";
  o << "  \"stages\": {\n    \"dds_hop\": " << json_percentiles(r.dds_hop) << ",\n    \"e2e\": "
    << (r.e2e ? json_percentiles(*r.e2e) : "null") << ",\n    \"e2e_stages\": {";
  for (std::size_t i = 0; i < r.e2e_stages.size(); ++i) {
    o << (i ? ", " : "") << quoted(r.e2e_stages[i].first) << ": " << json_percentiles(r.e2e_stages[i].second);
  }
  o << "}\n  },\n  \"dds_received\": " << r.dds_received << ",\n  \"loops\": [\n";
  for (std::size_t i = 0; i < r.loops.size(); ++i) {
    const LoopResult& l = r.loops[i];
    o << "    {\"name\": " << quoted(l.name) << ", \"priority\": " << l.priority << ", \"interval_us\": " << l.interval_us
      << ", \"got_fifo\": " << (l.got_fifo ? "true" : "false") << ", \"wakeup\": " << json_percentiles(l.wakeup)
      << ", \"cyclictest\": " << json_percentiles(l.cyclictest) << ", \"ratio_p99\": " << opt(loop_ratio(l)) << "}"
      << (i + 1 < r.loops.size() ? "," : "") << "\n";
  }
  o << "  ],\n  \"ratios\": {\"e2e_p99_over_dds_p99\": " << opt(e2e_ratio(r))
    << ", \"wakeup_p99_over_cyclictest_p99\": {";
  for (std::size_t i = 0; i < r.loops.size(); ++i) {
    o << (i ? ", " : "") << quoted(r.loops[i].name) << ": " << opt(loop_ratio(r.loops[i]));
  }
  o << "}},\n  \"daemon\": {\"ran\": " << (r.daemon_ran ? "true" : "false") << ", \"note\": " << quoted(r.daemon_note)
    << ", \"cpu_percent_of_one_core\": " << opt(r.daemon_cpu_percent) << ", \"rss_mib\": " << opt(r.daemon_rss_mib)
    << ", \"peak_rss_mib\": " << opt(r.daemon_peak_rss_mib)
    << ", \"alloc_violations\": " << opt(r.daemon_alloc_violations) << "},\n";
  o << "  \"bench_rt_alloc_violations\": " << r.bench_rt_alloc_violations << ",\n  \"goals\": [\n";
  for (std::size_t i = 0; i < r.goals.size(); ++i) {
    const Goal& g = r.goals[i];
    o << "    {\"name\": " << quoted(g.name) << ", \"limit\": " << quoted(g.limit) << ", \"value\": " << opt(g.value)
      << ", \"pass\": " << opt(g.pass) << "}" << (i + 1 < r.goals.size() ? "," : "") << "\n";
  }
  o << "  ]\n}\n";
  return o.str();
}

}  // namespace lfc::bench
