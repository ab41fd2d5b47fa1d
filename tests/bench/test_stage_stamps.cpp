// lfcd's side of the stage stamps (src/lfcd/threads/can_interface/stage_stamps.hpp) and the
// in-memory CAN backend as lfcd wires it, read back by the benchmark's parser (stages.hpp):
//   - the CAN interface pushes one StageStamps per new mocap sample once its command transfer
//     is written on the in-memory bus, none for a command rebuilt on an old sample;
//   - a full stage queue drops and counts, never blocks;
//   - the writer's file parses back to the same records, receipts and drop counts.
#include "stages.hpp"
#include "threads/can_interface/can_interface.hpp"
#include "threads/can_interface/memory_listener.hpp"
#include "threads/can_interface/stage_stamps.hpp"

#include "lfc/can/memory_bus.hpp"
#include "lfc/common/clock.hpp"
#include "lfc/lfcd/daemon_config.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <memory>
#include <thread>
#include <unistd.h>

namespace lfc::lfcd {
namespace {

std::string temp_path() {
  std::string name = "/tmp/lfc-stage-stamps-" + std::string(6, 'X');  // mkstemp's template
  const int fd = ::mkstemp(name.data());
  if (fd >= 0) ::close(fd);
  return name;
}

class CanInterfaceStages : public ::testing::Test {
 protected:
  CanInterfaceStages() : cfg_(DaemonConfig::load(LFC_TEST_LFCD_CONFIG)) {}

  /// Hands `c` to the CAN interface and runs one cycle.
  void run_cycle(const AttitudeCommand& c) {
    commands_.write(c);
    rt::CycleContext ctx;
    can_if_->cycle(ctx);
  }
  static AttitudeCommand command(std::uint64_t seq, std::int64_t mocap_receive_ns) {
    AttitudeCommand c;  // disarmed: the explicit stop, as in the benchmark
    c.seq = seq;
    c.mocap_sent_realtime_ns = 1'000'000 + static_cast<std::int64_t>(seq);
    c.mocap_receive_ns = mocap_receive_ns;
    c.reference_generated_ns = mocap_receive_ns + 1000;
    c.position_done_ns = mocap_receive_ns + 2000;
    return c;
  }
  void SetUp() override {
    bus_ = std::make_unique<can::MemoryBus>();
    node_ = std::make_unique<can::DroneCanNode>(bus_->a(), can::DroneCanNodeConfig{});
    can_if_ = std::make_unique<CanInterface>(cfg_, *node_, commands_, override_, health_, stages_.get());
  }

  DaemonConfig cfg_;
  std::unique_ptr<StageQueue> stages_ = std::make_unique<StageQueue>();
  std::unique_ptr<can::MemoryBus> bus_;
  std::unique_ptr<can::DroneCanNode> node_;
  rt::LatestValue<AttitudeCommand> commands_;
  rt::LatestValue<OutputOverride> override_;
  rt::LatestValue<BusHealth> health_;
  std::unique_ptr<CanInterface> can_if_;
};

TEST_F(CanInterfaceStages, OneRecordPerNewMocapSampleAfterItsTransferIsWritten) {
  // GIVEN a command built on a fresh sample
  const std::int64_t rx = mono_now_ns();
  const std::int64_t before = mono_now_ns();
  run_cycle(command(1, rx));
  // THEN one record with the chain's stamps and a CAN write after the position loop
  StageStamps s;
  ASSERT_TRUE(stages_->try_pop(s));
  EXPECT_EQ(s.sent_realtime_ns, 1'000'001);
  EXPECT_EQ(s.dds_receive_ns, rx);
  EXPECT_EQ(s.reference_ns, rx + 1000);
  EXPECT_EQ(s.position_ns, rx + 2000);
  EXPECT_GE(s.can_write_ns, before);
  EXPECT_LE(s.can_write_ns, mono_now_ns());
  // AND the stop transfer is on the bus, its last frame ending a command transfer
  can::Frame f;
  can::Frame last;
  int frames = 0;
  while (bus_->b().receive(f, 0) == can::IoStatus::ok) {
    if (f.len > 0 && ((f.id >> 8) & 0xFFFF) != 341) last = f;  // not NodeStatus
    ++frames;
  }
  EXPECT_GE(frames, 2);
  EXPECT_TRUE(bench::is_command_transfer_end(last.id, last.data[last.len - 1]));
  // WHEN the same command is seen again, or a new command reuses the old sample (the
  // generator's timeout cycle) THEN no record
  run_cycle(command(1, rx));
  run_cycle(command(2, rx));
  EXPECT_FALSE(stages_->try_pop(s));
  // WHEN a new sample arrives THEN a record again
  run_cycle(command(3, rx + 10'000'000));
  ASSERT_TRUE(stages_->try_pop(s));
  EXPECT_EQ(s.dds_receive_ns, rx + 10'000'000);
}

TEST_F(CanInterfaceStages, AFullStageQueueDropsAndCountsWithoutBlocking) {
  const std::int64_t rx = mono_now_ns();
  const std::size_t n = StageQueue::capacity() + 25;
  const auto t0 = std::chrono::steady_clock::now();
  for (std::size_t i = 0; i < n; ++i) {
    run_cycle(command(i + 1, rx + static_cast<std::int64_t>(i) * 1000));
    can::Frame f;
    while (bus_->b().receive(f, 0) == can::IoStatus::ok) {
    }
  }
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(5));
  EXPECT_EQ(stages_->size(), StageQueue::capacity());
  EXPECT_EQ(stages_->dropped(), 25U);
  StageStamps s;
  ASSERT_TRUE(stages_->try_pop(s));
  EXPECT_EQ(s.dds_receive_ns, rx);  // the oldest kept, the newest dropped
}

TEST(StageStampWriter, TheFileReadsBackAsWritten) {
  // GIVEN queued records and receipts, more records than the queue holds
  auto stages = std::make_unique<StageQueue>();
  auto receipts = std::make_unique<ReceiptQueue>();
  const std::size_t n = StageQueue::capacity() + 3;
  for (std::size_t i = 0; i < n; ++i) {
    const auto k = static_cast<std::int64_t>(i);
    (void)stages->try_push(StageStamps{100 + k, 200 + k, 300 + k, 400 + k, 500 + k});
  }
  const std::uint32_t end_id = (std::uint32_t{bench::kAttitudeSetpointDtid} << 8) | 100;
  (void)receipts->try_push(BusReceipt{7000, end_id, 0x41});
  (void)receipts->try_push(BusReceipt{6000, end_id, 0x81});
  const std::string path = temp_path();
  {
    // WHEN the writer drains them and finishes
    StageStampWriter w(path);
    EXPECT_EQ(w.drain(*stages, receipts.get()), StageQueue::capacity() + 2);
    (void)stages->try_push(StageStamps{9, 9, 9, 9, 9});
    w.finish(*stages, receipts.get());
  }
  // THEN the benchmark's parser sees every record in order, the command receipt, the drops
  const bench::StageFile f = bench::read_stage_file(path);
  std::remove(path.c_str());
  ASSERT_EQ(f.records.size(), StageQueue::capacity() + 1);
  for (std::size_t i = 0; i < StageQueue::capacity(); ++i) {
    const auto k = static_cast<std::int64_t>(i);
    EXPECT_EQ(f.records[i].sent_realtime_ns, 100 + k);
    EXPECT_EQ(f.records[i].dds_receive_ns, 200 + k);
    EXPECT_EQ(f.records[i].reference_ns, 300 + k);
    EXPECT_EQ(f.records[i].position_ns, 400 + k);
    EXPECT_EQ(f.records[i].can_write_ns, 500 + k);
  }
  const std::int64_t offset = f.records[0].realtime_minus_mono_ns;
  const std::int64_t expected = realtime_now_ns() - mono_now_ns();
  EXPECT_LT(std::llabs(offset - expected), 1'000'000'000LL);
  EXPECT_EQ(f.records.back().sent_realtime_ns, 9);
  EXPECT_EQ(f.receipts, (std::vector<std::int64_t>{7000}));
  EXPECT_EQ(f.other_receipts, 1U);
  EXPECT_EQ(f.dropped_records, 3U);
  EXPECT_EQ(f.dropped_receipts, 0U);
  EXPECT_TRUE(f.complete);
}

TEST(StageStampWriter, AnUnwritablePathIsNamed) {
  try {
    StageStampWriter w("/nonexistent/dir/stages.txt");
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("stage_stamps_file '/nonexistent/dir/stages.txt': cannot create"),
              std::string::npos)
        << e.what();
  }
}

TEST(MemoryBusListener, RecordsTheBusReceiveStampOfEachFrame) {
  // GIVEN the listener on the bus's far end WHEN lfcd's side sends two frames THEN two
  // receipts with the bus's receive stamps (taken in send()), the frames' IDs and tail bytes
  auto bus = std::make_unique<can::MemoryBus>();
  auto receipts = std::make_unique<ReceiptQueue>();
  MemoryBusListener listener(bus->b(), receipts.get());
  listener.start();
  const std::int64_t before = realtime_now_ns();
  can::Frame f;
  f.id = 0x4E2064;
  f.len = 2;
  f.data[1] = 0x45;
  ASSERT_EQ(bus->a().send(f), can::IoStatus::ok);
  const std::int64_t between = realtime_now_ns();
  f.data[1] = 0x46;
  ASSERT_EQ(bus->a().send(f), can::IoStatus::ok);
  const std::int64_t after = realtime_now_ns();
  for (int i = 0; i < 200 && listener.frames() < 2; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  listener.stop();
  BusReceipt r;
  ASSERT_TRUE(receipts->try_pop(r));
  EXPECT_EQ(r.can_id, 0x4E2064U);
  EXPECT_EQ(r.tail, 0x45);
  EXPECT_GE(r.receive_realtime_ns, before);
  EXPECT_LE(r.receive_realtime_ns, between);
  ASSERT_TRUE(receipts->try_pop(r));
  EXPECT_EQ(r.tail, 0x46);
  EXPECT_GE(r.receive_realtime_ns, between);
  EXPECT_LE(r.receive_realtime_ns, after);
  EXPECT_FALSE(receipts->try_pop(r));
}

}  // namespace
}  // namespace lfc::lfcd
