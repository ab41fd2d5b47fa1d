// DroneCAN transport: transfers to frames (golden), reassembly and its edge cases.
#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

#include "lfc/can/dronecan/bits.hpp"
#include "lfc/can/dronecan/candump.hpp"
#include "lfc/can/dronecan/messages.hpp"
#include "lfc/can/dronecan/transfer.hpp"

namespace dc = lfc::dronecan;
using lfc::can::Frame;

namespace {

constexpr std::int64_t kMs = 1'000'000;

std::string line(const Frame& f) {
  std::array<char, 32> b{};
  dc::format_frame(f, b);
  return b.data();
}

std::vector<Frame> raw_command_frames(std::uint8_t n, std::uint8_t src, std::uint8_t tid, std::int16_t base = 100) {
  dc::RawCommand m;
  m.cmd_count = n;
  for (std::uint8_t i = 0; i < n; ++i) m.cmd[i] = static_cast<std::int16_t>(base * (i + 1));
  std::array<Frame, dc::kMaxTransferFrames> out{};
  const std::size_t k = dc::encode_frames(m, 0, src, tid, out);
  return {out.begin(), out.begin() + static_cast<std::ptrdiff_t>(k)};
}

Frame parse(const char* text) {
  Frame f;
  EXPECT_EQ(dc::parse_frame_line(text, f), nullptr) << text;
  return f;
}

TEST(EncodeTransfer, SingleFrameGoldenVectors) {
  dc::NodeStatus ns;
  ns.uptime_sec = 0x12345678;
  ns.vendor_specific_status_code = 0xABCD;
  std::array<Frame, dc::kMaxTransferFrames> out{};
  ASSERT_EQ(dc::encode_frames(ns, 16, 10, 0, out), 1u);
  EXPECT_EQ(line(out[0]), "1001550A#7856341200CDABC0");
  const auto rc = raw_command_frames(0, 10, 0);
  dc::RawCommand m;
  m.cmd_count = 4;
  m.cmd = {0, 1000, 8191, -8192};
  ASSERT_EQ(dc::encode_frames(m, 0, 10, 0, out), 1u);
  EXPECT_EQ(line(out[0]), "0004060A#0003A03FF7C020C0");
}

TEST(EncodeTransfer, MultiFrameGoldenVector) {
  const auto f = raw_command_frames(8, 10, 1);
  ASSERT_EQ(f.size(), 3u);
  EXPECT_EQ(line(f[0]), "0004060A#AE7F64032002C081");
  EXPECT_EQ(line(f[1]), "0004060A#6401F405602BC021");
  EXPECT_EQ(line(f[2]), "0004060A#880341");
}

TEST(EncodeTransfer, RefusesBadArguments) {
  std::array<std::uint8_t, dc::kMaxPayloadBytes + 1> big{};
  std::array<Frame, dc::kMaxTransferFrames + 1> out{};
  EXPECT_EQ(dc::encode_message_transfer(0, 1030, 10, 0, 0, big, out), 0u);
  EXPECT_EQ(dc::encode_message_transfer(0, 1030, 0, 0, 0, std::span<const std::uint8_t>(big.data(), 3), out), 0u);
  EXPECT_EQ(dc::encode_message_transfer(32, 1030, 10, 0, 0, std::span<const std::uint8_t>(big.data(), 3), out), 0u);
  EXPECT_EQ(dc::encode_message_transfer(0, 1030, 10, 0, 0, std::span<const std::uint8_t>(big.data(), 20),
                                        std::span<Frame>(out.data(), 2)),
            0u);
}

TEST(TransferIds, CountPerTypeAndWrapAt32) {
  dc::TransferIdCounters c;
  for (int i = 0; i < 70; ++i) EXPECT_EQ(c.next(1030), i % 32);
  EXPECT_EQ(c.next(341), 0);
  EXPECT_EQ(c.next(341), 1);
  EXPECT_EQ(c.next(1030), 70 % 32);
  EXPECT_EQ(c.next(1030, 5), 0);
}

class Reassembly : public ::testing::Test {
 protected:
  dc::Reassembler rx{dc::kKnownTypes};
  std::int64_t now = 1'000 * kMs;

  /// Feeds frames 1 ms apart; returns the statuses.
  std::vector<dc::RxStatus> feed(const std::vector<Frame>& frames) {
    std::vector<dc::RxStatus> s;
    for (const auto& f : frames) {
      s.push_back(rx.accept(f, now));
      now += kMs;
    }
    return s;
  }
  std::vector<std::int16_t> last_cmd() {
    dc::RawCommand m;
    EXPECT_TRUE(dc::decode(rx.transfer().payload, m));
    return {m.cmd.begin(), m.cmd.begin() + m.cmd_count};
  }
};

TEST_F(Reassembly, GoldenMultiFrameTransferCompletes) {
  const auto s = feed({parse("0004060A#AE7F64032002C081"), parse("0004060A#6401F405602BC021"), parse("0004060A#880341")});
  ASSERT_EQ(s.back(), dc::RxStatus::complete);
  EXPECT_EQ(s[0], dc::RxStatus::consumed);
  EXPECT_EQ(rx.transfer().src, 10);
  EXPECT_EQ(rx.transfer().transfer_id, 1);
  EXPECT_EQ(rx.transfer().priority, 0);
  EXPECT_EQ(last_cmd(), (std::vector<std::int16_t>{100, 200, 300, 400, 500, 600, 700, 800}));
}

TEST_F(Reassembly, InterleavedTransfersFromTwoSourcesBothComplete) {
  const auto a = raw_command_frames(12, 10, 3, 100);
  const auto b = raw_command_frames(12, 11, 3, -50);
  ASSERT_EQ(a.size(), b.size());
  int complete = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    for (const Frame* f : {&a[i], &b[i]}) {
      if (rx.accept(*f, now) == dc::RxStatus::complete) {
        ++complete;
        const auto cmd = last_cmd();
        ASSERT_EQ(cmd.size(), 12u);
        EXPECT_EQ(cmd[0], rx.transfer().src == 10 ? 100 : -50);
      }
    }
  }
  EXPECT_EQ(complete, 2);
  EXPECT_EQ(rx.stats().malformed(), 0u);
}

TEST_F(Reassembly, LostMiddleFrameDropsTheTransferAndTheNextOneCompletes) {
  auto f = raw_command_frames(12, 10, 4);  // 21 bytes + CRC: 4 frames
  ASSERT_EQ(f.size(), 4u);
  f.erase(f.begin() + 1);
  const auto s = feed(f);
  for (auto x : s) EXPECT_NE(x, dc::RxStatus::complete);
  EXPECT_GE(rx.stats().of(dc::RxStatus::wrong_toggle), 1u);
  const auto next = feed(raw_command_frames(12, 10, 5));
  EXPECT_EQ(next.back(), dc::RxStatus::complete);
}

TEST_F(Reassembly, TwoLostFramesAreCaughtByTheCrc) {
  auto f = raw_command_frames(20, 10, 4);  // 35 bytes + CRC: 6 frames
  ASSERT_EQ(f.size(), 6u);
  f.erase(f.begin() + 1, f.begin() + 3);   // toggle sequence still lines up
  const auto s = feed(f);
  EXPECT_EQ(s.back(), dc::RxStatus::crc_mismatch);
}

TEST_F(Reassembly, DuplicateFrameIsIgnoredAndTheTransferCompletesOnce) {
  auto f = raw_command_frames(8, 10, 6);
  f.insert(f.begin() + 1, f[1]);
  const auto s = feed(f);
  EXPECT_EQ(s[2], dc::RxStatus::wrong_toggle);
  EXPECT_EQ(s.back(), dc::RxStatus::complete);
  EXPECT_EQ(last_cmd().size(), 8u);
}

TEST_F(Reassembly, RepeatedSingleFrameTransferIsADuplicate) {
  const auto f = raw_command_frames(4, 10, 9);
  ASSERT_EQ(f.size(), 1u);
  EXPECT_EQ(rx.accept(f[0], now), dc::RxStatus::complete);
  EXPECT_EQ(rx.accept(f[0], now + kMs), dc::RxStatus::duplicate);
  // After the 2 s transfer-ID timeout the same ID is a new transfer.
  EXPECT_EQ(rx.accept(f[0], now + 2'100 * kMs), dc::RxStatus::complete);
}

TEST_F(Reassembly, TransferIdWrapsFrom31To0) {
  for (int i = 0; i < 70; ++i) {
    const auto s = feed(raw_command_frames(8, 10, static_cast<std::uint8_t>(i % 32)));
    ASSERT_EQ(s.back(), dc::RxStatus::complete) << "transfer " << i;
    EXPECT_EQ(rx.transfer().transfer_id, i % 32);
  }
}

TEST_F(Reassembly, StaleTransferAfterTheTimeoutIsDropped) {
  const auto f = raw_command_frames(8, 10, 7);
  EXPECT_EQ(rx.accept(f[0], now), dc::RxStatus::consumed);
  EXPECT_EQ(rx.accept(f[1], now + kMs), dc::RxStatus::consumed);
  // The last frame arrives 2.5 s later: the slot timed out, the transfer is gone.
  EXPECT_EQ(rx.accept(f[2], now + 2'500 * kMs), dc::RxStatus::missing_start);
  EXPECT_EQ(rx.stats().incomplete, 1u);
  EXPECT_EQ(rx.active_slots(), 0u);
}

TEST_F(Reassembly, MissingStartIsCounted) {
  const auto f = raw_command_frames(8, 10, 7);
  EXPECT_EQ(rx.accept(f[1], now), dc::RxStatus::missing_start);
  EXPECT_EQ(rx.accept(f[2], now), dc::RxStatus::missing_start);
  EXPECT_EQ(rx.stats().of(dc::RxStatus::missing_start), 2u);
}

TEST_F(Reassembly, StartFrameWithToggleSetIsWrong) {
  Frame f = raw_command_frames(8, 10, 7)[0];
  f.data[7] = static_cast<std::uint8_t>(f.data[7] | 0x20);
  EXPECT_EQ(rx.accept(f, now), dc::RxStatus::wrong_toggle);
}

TEST_F(Reassembly, CorruptedPayloadFailsTheCrc) {
  auto f = raw_command_frames(8, 10, 7);
  f[1].data[2] ^= 0x01;
  EXPECT_EQ(feed(f).back(), dc::RxStatus::crc_mismatch);
}

TEST_F(Reassembly, OversizeTransferIsDroppedWithoutOverflow) {
  // 40 frames of a NodeStatus "transfer" (max 7 bytes): dropped as oversize on the 2nd frame.
  Frame f;
  f.id = dc::message_can_id(16, 341, 20);
  f.len = 8;
  f.data[7] = dc::make_tail(true, false, false, 1);
  EXPECT_EQ(rx.accept(f, now), dc::RxStatus::consumed);
  bool toggle = true;
  dc::RxStatus last = dc::RxStatus::consumed;
  for (int i = 0; i < 40; ++i) {
    f.data[7] = dc::make_tail(false, false, toggle, 1);
    last = rx.accept(f, now);
    if (last != dc::RxStatus::consumed) break;
    toggle = !toggle;
  }
  EXPECT_EQ(last, dc::RxStatus::oversize);
  // A long multi-frame RawCommand beyond 35 bytes is oversize too.
  Frame g;
  g.id = dc::message_can_id(0, 1030, 21);
  g.len = 8;
  g.data[7] = dc::make_tail(true, false, false, 0);
  EXPECT_EQ(rx.accept(g, now), dc::RxStatus::consumed);
  toggle = true;
  for (int i = 0; i < 10 && last != dc::RxStatus::oversize; ++i) {
    g.data[7] = dc::make_tail(false, false, toggle, 0);
    last = rx.accept(g, now);
    toggle = !toggle;
  }
  EXPECT_EQ(last, dc::RxStatus::oversize);
}

TEST_F(Reassembly, ForeignFramesAreCountedAndDropped) {
  Frame std11;
  std11.extended = false;
  std11.id = 0x123;
  std11.len = 1;
  EXPECT_EQ(rx.accept(std11, now), dc::RxStatus::not_extended);
  Frame unknown;
  unknown.id = dc::message_can_id(16, 4242, 20);
  unknown.len = 1;
  unknown.data[0] = 0xC0;
  EXPECT_EQ(rx.accept(unknown, now), dc::RxStatus::unknown_type);
  Frame service;
  service.id = dc::service_can_id(16, 1, true, 10, 20);
  service.len = 1;
  service.data[0] = 0xC0;
  EXPECT_EQ(rx.accept(service, now), dc::RxStatus::service_frame);
  Frame empty;
  empty.id = dc::message_can_id(16, 341, 20);
  empty.len = 0;
  EXPECT_EQ(rx.accept(empty, now), dc::RxStatus::empty_frame);
  Frame anon;
  anon.id = dc::anonymous_can_id(16, 77, 1);
  anon.len = 8;
  anon.data[7] = dc::make_tail(true, false, false, 0);
  EXPECT_EQ(rx.accept(anon, now), dc::RxStatus::anonymous_multi);
  EXPECT_EQ(rx.stats().malformed(), 2u);  // empty + anonymous multi-frame
}

TEST_F(Reassembly, RandomMessagesSurviveFramingInBothDirections) {
  std::mt19937 rng(99);
  std::array<std::uint8_t, 128> next_tid{};  // each source counts its own transfer IDs
  for (int i = 0; i < 300; ++i) {
    dc::EscStatus m;
    m.error_count = static_cast<std::uint32_t>(rng());
    m.rpm = static_cast<std::int32_t>(rng() % 200000) - 100000;
    m.esc_index = static_cast<std::uint8_t>(rng() % 32);
    m.voltage = dc::half_to_float(dc::float_to_half(static_cast<float>(rng() % 5000) / 100.0F));
    std::array<Frame, dc::kMaxTransferFrames> out{};
    const auto src = static_cast<std::uint8_t>(rng() % 127 + 1);
    const std::uint8_t tid = next_tid[src];
    next_tid[src] = static_cast<std::uint8_t>((tid + 1) % 32);
    const std::size_t n = dc::encode_frames(m, 24, src, tid, out);
    ASSERT_EQ(n, 3u);
    dc::RxStatus s = dc::RxStatus::consumed;
    for (std::size_t k = 0; k < n; ++k) s = rx.accept(out[k], now);
    now += 3 * kMs;
    ASSERT_EQ(s, dc::RxStatus::complete);
    dc::EscStatus back;
    ASSERT_TRUE(dc::decode(rx.transfer().payload, back));
    EXPECT_EQ(back.error_count, m.error_count);
    EXPECT_EQ(back.rpm, m.rpm);
    EXPECT_EQ(back.esc_index, m.esc_index);
    EXPECT_EQ(back.voltage, m.voltage);
    EXPECT_EQ(rx.transfer().src, src);
  }
}

TEST_F(Reassembly, ManySourcesAtOnceDoNotExhaustOrCorruptSlots) {
  // 40 sources start a transfer (more than the 32 slots); those that got a slot complete.
  std::vector<std::vector<Frame>> t;
  for (std::uint8_t s = 1; s <= 40; ++s) t.push_back(raw_command_frames(8, s, 0));
  for (auto& x : t) (void)rx.accept(x[0], now);
  EXPECT_EQ(rx.active_slots(), dc::Reassembler::kSlots);
  EXPECT_EQ(rx.stats().of(dc::RxStatus::no_slot), 8u);
  int complete = 0;
  for (auto& x : t) {
    (void)rx.accept(x[1], now);
    if (rx.accept(x[2], now) == dc::RxStatus::complete) ++complete;
  }
  EXPECT_EQ(complete, 32);
}

}  // namespace
