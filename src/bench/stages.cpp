#include "stages.hpp"

#include <algorithm>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace lfc::bench {

bool is_command_transfer_end(std::uint32_t can_id, std::uint8_t tail) noexcept {
  if ((can_id & 0x80U) != 0) return false;  // service frame
  const auto dtid = static_cast<std::uint16_t>((can_id >> 8) & 0xFFFFU);
  return (dtid == kAttitudeSetpointDtid || dtid == kRawCommandDtid) && (tail & 0x40U) != 0;
}

StageFile read_stage_file(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error("lfcd stage stamps " + path + ": cannot open");
  StageFile out;
  std::string line;
  int n = 0;
  const auto bad = [&](const std::string& why) {
    return std::runtime_error("lfcd stage stamps " + path + ":" + std::to_string(n) + ": " + why + ": '" + line + "'");
  };
  while (std::getline(f, line)) {
    ++n;
    if (line.empty() || line[0] == '#') continue;
    std::istringstream in(line);
    std::string tag;
    in >> tag;
    if (tag == "m") {
      StageRecord r;
      if (!(in >> r.sent_realtime_ns >> r.dds_receive_ns >> r.reference_ns >> r.position_ns >> r.can_write_ns >>
            r.realtime_minus_mono_ns)) {
        throw bad("expected 6 integers after 'm'");
      }
      out.records.push_back(r);
    } else if (tag == "r") {
      long long stamp = 0;
      unsigned long id = 0;
      unsigned tail = 0;
      if (!(in >> stamp >> id >> tail) || tail > 255) throw bad("expected stamp, CAN ID and tail byte after 'r'");
      if (is_command_transfer_end(static_cast<std::uint32_t>(id), static_cast<std::uint8_t>(tail))) {
        out.receipts.push_back(stamp);
      } else {
        ++out.other_receipts;
      }
    } else if (tag == "dropped") {
      if (!(in >> out.dropped_records >> out.dropped_receipts)) throw bad("expected two counts after 'dropped'");
      out.complete = true;
    } else {
      throw bad("unknown record '" + tag + "'");
    }
  }
  std::sort(out.receipts.begin(), out.receipts.end());
  return out;
}

std::uint64_t match_e2e(const std::vector<std::int64_t>& sends, const std::vector<std::int64_t>& receives,
                        UsHistogram& into) {
  std::uint64_t unmatched = 0;
  auto rx = receives.begin();
  for (std::size_t i = 0; i < sends.size(); ++i) {
    rx = std::lower_bound(rx, receives.end(), sends[i]);
    const bool before_next = rx != receives.end() && (i + 1 == sends.size() || *rx < sends[i + 1]);
    if (before_next) {
      into.add_ns(*rx - sends[i]);
    } else {
      ++unmatched;
    }
  }
  return unmatched;
}

std::vector<std::pair<std::string, Percentiles>> stage_breakdown(const std::vector<StageRecord>& records,
                                                                 const std::vector<std::int64_t>& receives,
                                                                 std::int64_t limit_us, std::uint64_t& no_receive) {
  std::vector<UsHistogram> h;
  for (std::size_t i = 0; i < kStageNames.size(); ++i) h.emplace_back(limit_us);
  no_receive = 0;
  for (std::size_t i = 0; i < records.size(); ++i) {
    const StageRecord& r = records[i];
    h[0].add_ns(r.dds_receive_ns + r.realtime_minus_mono_ns - r.sent_realtime_ns);
    h[1].add_ns(r.reference_ns - r.dds_receive_ns);
    h[2].add_ns(r.position_ns - r.reference_ns);
    h[3].add_ns(r.can_write_ns - r.position_ns);
    const std::int64_t from = r.position_ns + r.realtime_minus_mono_ns;
    const auto rx = std::lower_bound(receives.begin(), receives.end(), from);
    const bool before_next = rx != receives.end() &&
                             (i + 1 == records.size() ||
                              *rx < records[i + 1].position_ns + records[i + 1].realtime_minus_mono_ns);
    if (before_next) {
      h[4].add_ns(*rx - (r.can_write_ns + r.realtime_minus_mono_ns));
    } else {
      ++no_receive;
    }
  }
  std::vector<std::pair<std::string, Percentiles>> out;
  for (std::size_t i = 0; i < kStageNames.size(); ++i) out.emplace_back(kStageNames[i], h[i].summary());
  return out;
}

Percentiles chain_summary(const std::vector<StageRecord>& records, std::int64_t limit_us) {
  UsHistogram h(limit_us);
  for (const StageRecord& r : records) h.add_ns(r.can_write_ns - r.dds_receive_ns);
  return h.summary();
}

}  // namespace lfc::bench
