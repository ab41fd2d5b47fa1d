#pragma once
// The independent reader of the tests: tests/mcap/mcap-reader/read.mjs, Foxglove's @mcap/core
// (stream and indexed readers) and @mcap/support (zstd) on Node.js, installed from the npm
// registry with `npm ci` on first use. Its output is one fact per line (see read.mjs); Facts
// splits it into words. Needs LFC_MCAP_READER_DIR.
#include "test_support.hpp"

#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

namespace lfc::mcap::test {

struct Facts {
  int exit_code = -1;
  std::string out;
  std::vector<std::vector<std::string>> lines;
  /// Every line whose first word is `what`, without that word.
  [[nodiscard]] std::vector<std::vector<std::string>> all(const std::string& what) const {
    std::vector<std::vector<std::string>> r;
    for (const auto& l : lines) {
      if (!l.empty() && l[0] == what) r.emplace_back(l.begin() + 1, l.end());
    }
    return r;
  }
};

/// Runs read.mjs on `file` (with `extra` arguments, e.g. "--seek A B"). The npm install's
/// failure is returned as the result (exit code and npm's output), never skipped.
inline Facts mcap_core_read(const std::string& file, const std::string& extra = "") {
  const std::string dir = LFC_MCAP_READER_DIR;
  Facts f;
  // Tests run in parallel (ctest -j): one installs under the lock, the others wait for it and
  // then see its marker, written only after a complete install (npm ci empties node_modules
  // first, marker included), so no test reads a half-made tree or installs over another.
  if (!std::filesystem::exists(std::filesystem::path(dir) / "node_modules" / ".lfc-installed")) {
    const auto ci = lfc::dds::test::run(
        "cd " + dir + " && flock .npm-ci.lock sh -c "
        "'[ -f node_modules/.lfc-installed ] || { npm ci --no-audit --no-fund && touch node_modules/.lfc-installed; }'");
    if (ci.exit_code != 0) {
      f.exit_code = ci.exit_code;
      f.out = "npm ci in " + dir + " failed:\n" + ci.out;
      return f;
    }
  }
  const auto r = lfc::dds::test::run("node " + dir + "/read.mjs " + file + " " + extra);
  f.exit_code = r.exit_code;
  f.out = r.out;
  std::istringstream in(r.out);
  for (std::string l; std::getline(in, l);) {
    std::istringstream words(l);
    std::vector<std::string> w;
    for (std::string x; words >> x;) w.push_back(x);
    f.lines.push_back(std::move(w));
  }
  return f;
}

}  // namespace lfc::mcap::test
