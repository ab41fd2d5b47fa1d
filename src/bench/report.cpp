#include "report.hpp"

#include "lfc/common/json.hpp"

#include <cstdio>
#include <sstream>
#include <type_traits>

namespace lfc::bench {

namespace {

std::string num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

using json::Json;

/// A figure that may not have been measured: null then.
template <class T>
Json opt(const std::optional<T>& v) {
  if (!v) return nullptr;
  if constexpr (std::is_same_v<T, bool>) {
    return *v;
  } else {
    return json::number(static_cast<double>(*v));
  }
}
Json json_percentiles(const Percentiles& p) {
  return {{"count", p.count},
          {"overflows", p.overflows},
          {"p50_us", json::number(p.p50_us)},
          {"p99_us", json::number(p.p99_us)},
          // null unless 10 samples lie beyond it (10000 samples or more)
          {"p999_us", p.resolves(0.999) ? json::number(p.p999_us) : Json(nullptr)},
          {"max_us", json::number(p.max_us)},
          {"mean_us", json::number(p.mean_us)}};
}
std::optional<double> ratio(double num_v, double den_v) {
  if (den_v <= 0.0) return std::nullopt;
  return num_v / den_v;
}
std::string row(const std::string& name, const Percentiles& p) {
  char p999[32] = "-";  // under 10 samples beyond it: not a figure
  if (p.resolves(0.999)) std::snprintf(p999, sizeof p999, "%.0f", p.p999_us);
  char buf[200];
  std::snprintf(buf, sizeof buf, "%-44s %8llu %9.0f %9.0f %9s %9.0f%s\n", name.c_str(),
                static_cast<unsigned long long>(p.count), p.p50_us, p.p99_us, p999, p.max_us,
                p.count < kSamplesWanted ? "  (few)" : "");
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
  const double e2e_limit = r.load ? 1.25 : 1.10;
  r.goals.push_back({"e2e_p99_over_dds_p99", r.load ? "<= 1.25" : "<= 1.10", e2e, le(e2e, e2e_limit)});
  for (const LoopResult& l : r.loops) {
    const auto v = loop_ratio(l);
    r.goals.push_back({"wakeup_p99_over_cyclictest_p99." + l.name, "<= 1.1", v, le(v, 1.1)});
  }
  r.goals.push_back({"daemon_cpu_percent_of_one_core", "<= 3", r.daemon_cpu_percent, le(r.daemon_cpu_percent, 3.0)});
  r.goals.push_back({"daemon_rss_mib", "<= 40", r.daemon_rss_mib, le(r.daemon_rss_mib, 40.0)});
  std::optional<double> violations;
  if (r.daemon_alloc_violations) violations = static_cast<double>(*r.daemon_alloc_violations);
  r.goals.push_back({"daemon_rt_alloc_violations", "== 0", violations, le(violations, 0.0)});
  std::optional<double> chain_p50, chain_p99;
  if (r.chain && r.chain->count > 0) {
    chain_p50 = r.chain->p50_us;
    chain_p99 = r.chain->p99_us;
  }
  r.goals.push_back({"chain_dds_receive_to_can_write_p50_us", "<= 30", chain_p50, le(chain_p50, 30.0)});
  r.goals.push_back({"chain_dds_receive_to_can_write_p99_us", "<= 100", chain_p99, le(chain_p99, 100.0)});
}

std::string format_table(const Results& r) {
  std::ostringstream o;
  o << "lfc-bench: " << r.cpus << " CPUs, kernel " << r.kernel << ", " << (r.load ? "stress-ng load" : "no load")
    << ", " << num(r.duration_s) << " s in " << r.rounds << " rounds of " << r.slices_per_round << " x " << r.slice_ms << " ms slices\n";
  o << "CAN stage: " << r.can_backend << (r.can_backend_note.empty() ? "" : ": " + r.can_backend_note) << "\n";
  o << r.dds_security << "\n\n";
  char head[200];
  std::snprintf(head, sizeof head, "%-44s %8s %9s %9s %9s %9s\n", "stage (us)", "count", "p50", "p99", "p99.9", "max");
  o << head;
  o << row("dds_hop (publisher process -> take)", r.dds_hop);
  if (r.e2e) {
    o << row("e2e (publish -> CAN receive)", *r.e2e);
    for (const auto& [name, p] : r.e2e_stages) o << row("  " + name, p);
    if (r.chain) o << row("chain in lfcd (DDS receive -> CAN write)", *r.chain);
  } else {
    o << "e2e                                           not run: " << r.daemon_note << "\n";
  }
  for (const LoopResult& l : r.loops) {
    const std::string tag = l.name + " p" + std::to_string(l.priority) + " " + std::to_string(l.interval_us) + "us";
    o << row("wakeup " + tag + (l.got_fifo ? "" : " (NO FIFO)"), l.wakeup);
    o << row("cyclictest " + tag, l.cyclictest);
  }
  o << "\ncount: the samples behind each row. p99.9 is printed only where 10 samples lie beyond it\n"
       "(10000 or more); \"(few)\": fewer than " << kSamplesWanted << ", so p99 is one of the last "
    << kSamplesWanted / 100 << " or fewer samples: run longer (--duration-s).\n";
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
  Json doc = {{"tool", "lfc-bench"}};
  doc["machine"] = {{"cpus", r.cpus},
                    {"kernel", r.kernel},
                    {"load", r.load},
                    {"duration_s", json::number(r.duration_s)},
                    {"slice_ms", r.slice_ms},
                    {"rounds", r.rounds},
                    {"slices_per_round", r.slices_per_round},
                    {"can_backend", r.can_backend},
                    {"can_backend_note", r.can_backend_note},
                    {"dds_security", r.dds_security}};
  Json e2e_stages = Json::object();
  for (const auto& [name, p] : r.e2e_stages) e2e_stages[name] = json_percentiles(p);
  doc["stages"] = {{"dds_hop", json_percentiles(r.dds_hop)},
                   {"e2e", r.e2e ? json_percentiles(*r.e2e) : Json(nullptr)},
                   {"e2e_stages", std::move(e2e_stages)},
                   {"chain_dds_receive_to_can_write", r.chain ? json_percentiles(*r.chain) : Json(nullptr)}};
  doc["dds_received"] = r.dds_received;
  Json loops = Json::array();
  Json loop_ratios = Json::object();
  for (const LoopResult& l : r.loops) {
    Json one = {{"name", l.name},
                {"priority", l.priority},
                {"interval_us", l.interval_us},
                {"got_fifo", l.got_fifo},
                {"wakeup", json_percentiles(l.wakeup)},
                {"cyclictest", json_percentiles(l.cyclictest)},
                {"ratio_p99", opt(loop_ratio(l))}};
    loops.push_back(std::move(one));
    loop_ratios[l.name] = opt(loop_ratio(l));
  }
  doc["loops"] = std::move(loops);
  doc["ratios"] = {{"e2e_p99_over_dds_p99", opt(e2e_ratio(r))}, {"wakeup_p99_over_cyclictest_p99", std::move(loop_ratios)}};
  doc["daemon"] = {{"ran", r.daemon_ran},
                   {"armed", r.daemon_armed},
                   {"landed", r.daemon_landed},
                   {"note", r.daemon_note},
                   {"cpu_percent_of_one_core", opt(r.daemon_cpu_percent)},
                   {"rss_mib", opt(r.daemon_rss_mib)},
                   {"peak_rss_mib", opt(r.daemon_peak_rss_mib)},
                   {"alloc_violations", opt(r.daemon_alloc_violations)}};
  doc["bench_rt_alloc_violations"] = r.bench_rt_alloc_violations;
  Json goals = Json::array();
  for (const Goal& g : r.goals) {
    Json one = {{"name", g.name}, {"limit", g.limit}, {"value", opt(g.value)}, {"pass", opt(g.pass)}};
    goals.push_back(std::move(one));
  }
  doc["goals"] = std::move(goals);
  return json::dump(doc, 2);
}

}  // namespace lfc::bench
