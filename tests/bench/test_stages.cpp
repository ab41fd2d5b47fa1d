// Stage B's arithmetic (stages.hpp): which frames end a command transfer, lfcd's stage-stamp
// file read back with errors named, the send/receive pairing, the per-stage breakdown against
// hand-computed figures, and the JSON carrying every e2e stage when stage B ran.
#include "report.hpp"
#include "stages.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <string>
#include <unistd.h>

namespace lfc::bench {
namespace {

std::uint32_t message_id(std::uint16_t dtid, std::uint8_t src) {
  return (std::uint32_t{dtid} << 8) | src;  // priority 0, message frame
}

class TempFile {
 public:
  explicit TempFile(const std::string& text) {
    std::string name = "/tmp/lfc-bench-stages-" + std::string(6, 'X');  // mkstemp's template
    const int fd = ::mkstemp(name.data());
    if (fd < 0) throw std::runtime_error("mkstemp failed");
    ::close(fd);
    path_ = name;
    std::ofstream(path_) << text;
  }
  ~TempFile() { std::remove(path_.c_str()); }
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  [[nodiscard]] const std::string& path() const { return path_; }

 private:
  std::string path_;
};

TEST(Stages, OnlyTheLastFrameOfACommandTransferCounts) {
  EXPECT_TRUE(is_command_transfer_end(message_id(kAttitudeSetpointDtid, 100), 0x40 | 5));
  EXPECT_TRUE(is_command_transfer_end(message_id(kRawCommandDtid, 100), 0xC0 | 5));  // single frame
  EXPECT_FALSE(is_command_transfer_end(message_id(kAttitudeSetpointDtid, 100), 0x80 | 5));  // first of two
  EXPECT_FALSE(is_command_transfer_end(message_id(341, 100), 0xC0));                        // NodeStatus
  EXPECT_FALSE(is_command_transfer_end(message_id(kRawCommandDtid, 100) | 0x80U, 0xC0));    // service bit
}

TEST(Stages, ReadsRecordsCommandReceiptsAndTheDroppedLine) {
  const std::uint32_t cmd = message_id(kAttitudeSetpointDtid, 100);
  const TempFile f("# header\nm 1 2 3 4 5 6\nr 30 " + std::to_string(cmd) + " 64\nr 20 " + std::to_string(cmd) +
                   " 96\nr 25 " + std::to_string(cmd) + " 128\nm 7 8 9 10 11 12\ndropped 3 4\n");
  const StageFile s = read_stage_file(f.path());
  ASSERT_EQ(s.records.size(), 2U);
  EXPECT_EQ(s.records[0].sent_realtime_ns, 1);
  EXPECT_EQ(s.records[0].dds_receive_ns, 2);
  EXPECT_EQ(s.records[0].reference_ns, 3);
  EXPECT_EQ(s.records[0].position_ns, 4);
  EXPECT_EQ(s.records[0].can_write_ns, 5);
  EXPECT_EQ(s.records[0].realtime_minus_mono_ns, 6);
  EXPECT_EQ(s.records[1].can_write_ns, 11);
  EXPECT_EQ(s.receipts, (std::vector<std::int64_t>{20, 30}));  // sorted; the first frame (128) left out
  EXPECT_EQ(s.other_receipts, 1U);
  EXPECT_EQ(s.dropped_records, 3U);
  EXPECT_EQ(s.dropped_receipts, 4U);
  EXPECT_TRUE(s.complete);
}

TEST(Stages, AMalformedLineIsNamedWithFileAndLine) {
  const TempFile f("# header\nm 1 2 3 4 5 6\nm 1 2\n");
  try {
    (void)read_stage_file(f.path());
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()),
              "lfcd stage stamps " + f.path() + ":3: expected 6 integers after 'm': 'm 1 2'");
  }
  const TempFile g("x 1\n");
  EXPECT_THROW((void)read_stage_file(g.path()), std::runtime_error);
  EXPECT_THROW((void)read_stage_file("/nonexistent/stages.txt"), std::runtime_error);
  const TempFile h("m 1 2 3 4 5 6\n");
  EXPECT_FALSE(read_stage_file(h.path()).complete);  // lfcd did not end cleanly
}

TEST(Stages, EachSendPairsWithTheFirstReceiveBeforeTheNextSend) {
  UsHistogram h(1000);
  // Sends at 0, 10, 20 ms; receives at 2 ms, 3 ms (a second one for the same send), 25 ms.
  const std::vector<std::int64_t> sends{0, 10'000'000, 20'000'000};
  const std::vector<std::int64_t> receives{2'000'000, 3'000'000, 25'000'000};
  EXPECT_EQ(match_e2e(sends, receives, h), 1U);  // the 10 ms send has none
  const Percentiles p = h.summary();
  EXPECT_EQ(p.count, 2U);
  EXPECT_DOUBLE_EQ(p.max_us, 5000.0);
}

TEST(Stages, BreakdownMatchesHandComputedStages) {
  // GIVEN two records 10 ms apart with stages 300, 50, 20, 10 us, CLOCK_REALTIME 500 s ahead of
  // CLOCK_MONOTONIC, and a CAN receive 5 us after the first record's write only
  constexpr std::int64_t kOffset = 500'000'000'000;
  std::vector<StageRecord> records;
  for (int i = 0; i < 2; ++i) {
    StageRecord r;
    r.sent_realtime_ns = 1'000'000'000'000 + i * 10'000'000;
    r.realtime_minus_mono_ns = kOffset;
    r.dds_receive_ns = r.sent_realtime_ns - kOffset + 300'000;
    r.reference_ns = r.dds_receive_ns + 50'000;
    r.position_ns = r.reference_ns + 20'000;
    r.can_write_ns = r.position_ns + 10'000;
    records.push_back(r);
  }
  const std::vector<std::int64_t> receives{records[0].can_write_ns + kOffset + 5'000};
  std::uint64_t no_receive = 0;
  // WHEN broken down
  const auto stages = stage_breakdown(records, receives, 1000, no_receive);
  // THEN every stage is there, in chain order, with the figures above
  ASSERT_EQ(stages.size(), kStageNames.size());
  const double expected_us[] = {300, 50, 20, 10, 5};
  for (std::size_t i = 0; i < stages.size(); ++i) {
    EXPECT_EQ(stages[i].first, kStageNames[i]);
    EXPECT_DOUBLE_EQ(stages[i].second.p50_us, expected_us[i]) << stages[i].first;
    EXPECT_DOUBLE_EQ(stages[i].second.max_us, expected_us[i]) << stages[i].first;
    EXPECT_EQ(stages[i].second.count, i + 1 < stages.size() ? 2U : 1U) << stages[i].first;
  }
  EXPECT_EQ(no_receive, 1U);
}

TEST(Stages, JsonCarriesEveryE2eStageWhenStageBRan) {
  Results r;
  r.dds_hop.count = 10;
  r.e2e = Percentiles{};
  std::uint64_t no_receive = 0;
  r.e2e_stages = stage_breakdown({}, {}, 1000, no_receive);
  r.can_backend = "memory";
  evaluate_goals(r);
  const std::string js = format_json(r);
  // The file is pretty-printed, one key per line: each stage's object is compared as parsed.
  const nlohmann::ordered_json doc = nlohmann::ordered_json::parse(js);
  for (const char* name : kStageNames) {
    EXPECT_EQ(doc["stages"]["e2e_stages"][name].dump(),
              R"({"count":0,"overflows":0,"p50_us":0,"p99_us":0,"p999_us":null,"max_us":0,"mean_us":0})")
        << name;
  }
  EXPECT_NE(js.find("\"can_backend\": \"memory\""), std::string::npos);
  Results none;
  evaluate_goals(none);
  EXPECT_NE(format_json(none).find("\"e2e_stages\": {}"), std::string::npos);
  EXPECT_NE(format_json(none).find("\"can_backend\": \"none\""), std::string::npos);
}

}  // namespace
}  // namespace lfc::bench
