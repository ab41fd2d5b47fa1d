#include "cyclictest.hpp"

#include <fstream>
#include <sstream>
#include <stdexcept>

namespace lfc::bench {

std::vector<std::string> cyclictest_argv(const CyclictestSpec& spec) {
  return {"cyclictest", "-q", "-m", "--default-system", "-t", "1",
          "-p", std::to_string(spec.priority), "-i", std::to_string(spec.interval_us),
          "-l", std::to_string(spec.loops), "-h", std::to_string(spec.limit_us),
          "--histfile", spec.histfile};
}

std::unique_ptr<Child> start_cyclictest(const CyclictestSpec& spec) {
  ChildOptions o;
  o.stdout_file = "/dev/null";
  o.quiet_stderr = true;
  return std::make_unique<Child>(cyclictest_argv(spec), o);
}

namespace {
// "# Max Latencies: 00557" -> 557 (one thread).
bool tagged_number(const std::string& line, const std::string& tag, std::uint64_t& out) {
  if (line.rfind(tag, 0) != 0) return false;
  std::istringstream in(line.substr(tag.size()));
  return static_cast<bool>(in >> out);
}
}  // namespace

void parse_cyclictest_us_histogram(const std::string& path, UsHistogram& into) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error("cyclictest histogram " + path + ": cannot open (did cyclictest run?)");
  UsHistogram h(into.limit_us());
  std::string line;
  int line_no = 0;
  std::uint64_t max_us = 0, overflows = 0;
  bool have_max = false;
  while (std::getline(f, line)) {
    ++line_no;
    if (line.empty()) continue;
    if (line[0] == '#') {
      std::uint64_t v = 0;
      if (tagged_number(line, "# Max Latencies:", v)) {
        max_us = v;
        have_max = true;
      } else if (tagged_number(line, "# Histogram Overflows:", v)) {
        overflows = v;
      }
      continue;
    }
    std::istringstream in(line);
    std::int64_t us = 0;
    std::uint64_t count = 0;
    if (!(in >> us >> count)) {
      throw std::runtime_error("cyclictest histogram " + path + ":" + std::to_string(line_no) + ": '" + line +
                               "' is not 'US COUNT'");
    }
    h.add_us(us, count);
  }
  h.add_overflows(overflows);
  if (have_max) h.note_max_us(static_cast<double>(max_us));
  if (h.count() == 0) throw std::runtime_error("cyclictest histogram " + path + ": no samples");
  into.merge(h);
}

}  // namespace lfc::bench
