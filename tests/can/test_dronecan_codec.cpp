// Pure DroneCAN codec: checksums, CAN IDs, tail bytes, bit packing, float16, messages.
// Golden vectors from ../shared/reference/dronecan.md and the CRC check values.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "lfc/can/dronecan/bits.hpp"
#include "lfc/can/dronecan/can_id.hpp"
#include "lfc/can/dronecan/candump.hpp"
#include "lfc/can/dronecan/crc.hpp"
#include "lfc/can/dronecan/messages.hpp"

namespace dc = lfc::dronecan;

namespace {

std::string hex(std::span<const std::uint8_t> b) {
  static const char* k = "0123456789ABCDEF";
  std::string s;
  for (auto x : b) {
    s += k[x >> 4];
    s += k[x & 15];
  }
  return s;
}

template <typename Msg>
std::string encode_hex(const Msg& m) {
  std::array<std::uint8_t, Msg::kMaxBytes> buf{};
  const std::size_t n = dc::encode(m, buf);
  return hex(std::span<const std::uint8_t>(buf.data(), n));
}

TEST(Crc, Crc16CcittFalseCheckValues) {
  EXPECT_EQ(dc::crc16_ccitt_false("123456789"), 0x29B1);
  EXPECT_EQ(dc::crc16_ccitt_false("123"), 0x5BCE);
  EXPECT_EQ(dc::crc16_ccitt_false(""), 0xFFFF);
}

TEST(Crc, Crc64WeCheckValue) {
  static_assert(dc::crc64_we("123456789") == 0x62EC59E3F1A4F00AULL);
  EXPECT_EQ(dc::crc64_we("123456789"), 0x62EC59E3F1A4F00AULL);
}

TEST(Crc, TransferCrcOfEightEscRawCommandIsTheReferenceValue) {
  dc::RawCommand m;
  m.cmd_count = 8;
  for (int i = 0; i < 8; ++i) m.cmd[static_cast<std::size_t>(i)] = static_cast<std::int16_t>(100 * (i + 1));
  std::array<std::uint8_t, dc::RawCommand::kMaxBytes> buf{};
  const std::size_t n = dc::encode(m, buf);
  dc::Crc16 c;
  c.add_signature(dc::RawCommand::kSignature);
  c.add(std::span<const std::uint8_t>(buf.data(), n));
  EXPECT_EQ(c.value(), 0x7FAE);
}

TEST(CanId, MessageIdMatchesTheLayout) {
  EXPECT_EQ(dc::message_can_id(16, 341, 10), 0x1001550AU);
  EXPECT_EQ(dc::message_can_id(0, 1030, 10), 0x0004060AU);
  const dc::CanId c = dc::decode_can_id(0x1001550AU);
  EXPECT_EQ(c.kind, dc::FrameKind::message);
  EXPECT_EQ(c.priority, 16);
  EXPECT_EQ(c.dtid, 341);
  EXPECT_EQ(c.src, 10);
}

TEST(CanId, ServiceAndAnonymousIdsRoundTrip) {
  const std::uint32_t s = dc::service_can_id(30, 1, true, 42, 10);
  const dc::CanId cs = dc::decode_can_id(s);
  EXPECT_EQ(cs.kind, dc::FrameKind::service);
  EXPECT_EQ(cs.priority, 30);
  EXPECT_EQ(cs.dtid, 1);
  EXPECT_TRUE(cs.request);
  EXPECT_EQ(cs.dst, 42);
  EXPECT_EQ(cs.src, 10);
  const std::uint32_t a = dc::anonymous_can_id(24, 0x2ABC, 1);
  const dc::CanId ca = dc::decode_can_id(a);
  EXPECT_EQ(ca.kind, dc::FrameKind::anonymous);
  EXPECT_EQ(ca.discriminator, 0x2ABC);
  EXPECT_EQ(ca.dtid, 1);
  EXPECT_EQ(ca.src, 0);
}

TEST(CanId, EveryMessageIdRoundTrips) {
  for (unsigned prio = 0; prio < 32; prio += 7) {
    for (unsigned dtid = 0; dtid < 65536; dtid += 251) {
      for (unsigned src = 1; src < 128; src += 13) {
        const dc::CanId c = dc::decode_can_id(dc::message_can_id(static_cast<std::uint8_t>(prio),
                                                                 static_cast<std::uint16_t>(dtid),
                                                                 static_cast<std::uint8_t>(src)));
        ASSERT_EQ(c.kind, dc::FrameKind::message);
        ASSERT_EQ(c.priority, prio);
        ASSERT_EQ(c.dtid, dtid);
        ASSERT_EQ(c.src, src);
      }
    }
  }
}

TEST(Tail, AllTailBytesRoundTrip) {
  for (unsigned b = 0; b < 256; ++b) {
    const dc::Tail t = dc::parse_tail(static_cast<std::uint8_t>(b));
    EXPECT_EQ(dc::make_tail(t.start, t.end, t.toggle, t.transfer_id), b);
  }
  EXPECT_EQ(dc::make_tail(true, true, false, 0), 0xC0);
  EXPECT_EQ(dc::make_tail(true, false, false, 1), 0x81);
  EXPECT_EQ(dc::make_tail(false, true, false, 1), 0x41);
}

TEST(Float16, ReferenceValues) {
  EXPECT_EQ(dc::float_to_half(1.0F), 0x3C00);
  EXPECT_EQ(dc::float_to_half(-2.0F), 0xC000);
  EXPECT_EQ(dc::float_to_half(-65504.0F), 0xFBFF);
  EXPECT_EQ(dc::float_to_half(std::nanf("")), 0x7FFF);
  EXPECT_EQ(dc::float_to_half(0.0F), 0x0000);
  EXPECT_EQ(dc::float_to_half(-0.0F), 0x8000);
  EXPECT_EQ(dc::float_to_half(5.9604645e-8F), 0x0001);  // smallest subnormal
  EXPECT_EQ(dc::float_to_half(1e6F), 0x7BFF);            // saturated, not infinite
  EXPECT_EQ(dc::float_to_half(INFINITY), 0x7C00);
  EXPECT_EQ(dc::half_to_float(0x3C00), 1.0F);
  EXPECT_EQ(dc::half_to_float(0xFBFF), -65504.0F);
  EXPECT_TRUE(std::isnan(dc::half_to_float(0x7FFF)));
}

TEST(Float16, EveryFiniteHalfRoundTripsExactly) {
  for (unsigned h = 0; h < 65536; ++h) {
    const auto hh = static_cast<std::uint16_t>(h);
    const float f = dc::half_to_float(hh);
    if (std::isnan(f)) continue;
    ASSERT_EQ(dc::float_to_half(f), hh) << "half 0x" << std::hex << h;
  }
}

TEST(Float16, RoundsToNearest) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> d(-60000.0F, 60000.0F);
  for (int i = 0; i < 20000; ++i) {
    const float v = d(rng);
    const float back = dc::half_to_float(dc::float_to_half(v));
    // binary16 has an 11-bit significand: relative error at most 2^-11.
    ASSERT_LE(std::fabs(back - v), std::fabs(v) * (1.0F / 2048.0F) + 1e-7F) << v;
  }
}

TEST(Bits, FourteenBitValueIsLowByteThenTopSixBits) {
  std::array<std::uint8_t, 2> buf{};
  dc::BitWriter w(buf);
  w.write_signed(1000, 14);
  EXPECT_EQ(w.bit_offset(), 14u);
  EXPECT_EQ(buf[0], 0xE8);  // low byte
  EXPECT_EQ(buf[1], 0x03 << 2);  // top 6 bits, MSB first
  dc::BitReader r(buf);
  EXPECT_EQ(r.read_signed(14), 1000);
}

TEST(Bits, RandomFieldSequencesRoundTrip) {
  std::mt19937_64 rng(11);
  for (int round = 0; round < 500; ++round) {
    std::array<std::uint8_t, 64> buf{};
    std::array<std::pair<std::uint64_t, unsigned>, 24> fields{};
    dc::BitWriter w(buf);
    for (auto& f : fields) {
      f.second = static_cast<unsigned>(rng() % 20 + 1);
      f.first = rng() & ((1ULL << f.second) - 1);
      w.write_unsigned(f.first, f.second);
    }
    ASSERT_FALSE(w.overflow());
    dc::BitReader r(buf);
    for (const auto& f : fields) ASSERT_EQ(r.read_unsigned(f.second), f.first);
  }
}

TEST(Bits, WritingPastTheEndSetsOverflowAndStaysInside) {
  std::array<std::uint8_t, 3> storage{0, 0, 0xAA};
  dc::BitWriter w(std::span<std::uint8_t>(storage.data(), 2));
  w.write_unsigned(0xFFFFFF, 24);
  EXPECT_TRUE(w.overflow());
  EXPECT_EQ(storage[2], 0xAA);
  dc::BitReader r(std::span<const std::uint8_t>(storage.data(), 1));
  (void)r.read_unsigned(16);
  EXPECT_TRUE(r.underflow());
}

TEST(Messages, NodeStatusGolden) {
  dc::NodeStatus m;
  m.uptime_sec = 0x12345678;
  m.vendor_specific_status_code = 0xABCD;
  EXPECT_EQ(encode_hex(m), "7856341200CDAB");
}

TEST(Messages, RawCommandGolden) {
  dc::RawCommand m;
  m.cmd_count = 4;
  m.cmd[0] = 0;
  m.cmd[1] = 1000;
  m.cmd[2] = 8191;
  m.cmd[3] = -8192;
  EXPECT_EQ(encode_hex(m), "0003A03FF7C020");
}

TEST(Messages, RawCommandSaturatesOutOfRangeValues) {
  dc::RawCommand m;
  m.cmd_count = 2;
  m.cmd[0] = 9000;
  m.cmd[1] = -9000;
  std::array<std::uint8_t, dc::RawCommand::kMaxBytes> buf{};
  const std::size_t n = dc::encode(m, buf);
  dc::RawCommand back;
  ASSERT_TRUE(dc::decode(std::span<const std::uint8_t>(buf.data(), n), back));
  ASSERT_EQ(back.cmd_count, 2);
  EXPECT_EQ(back.cmd[0], 8191);
  EXPECT_EQ(back.cmd[1], -8192);
}

TEST(Messages, RawCommandTailArrayLengthComesFromThePayloadSize) {
  for (std::uint8_t n = 0; n <= 20; ++n) {
    dc::RawCommand m;
    m.cmd_count = n;
    for (std::uint8_t i = 0; i < n; ++i) m.cmd[i] = static_cast<std::int16_t>(i * 400 - 4000);
    std::array<std::uint8_t, dc::RawCommand::kMaxBytes> buf{};
    const std::size_t bytes = dc::encode(m, buf);
    EXPECT_EQ(bytes, (n * 14u + 7) / 8);
    dc::RawCommand back;
    ASSERT_TRUE(dc::decode(std::span<const std::uint8_t>(buf.data(), bytes), back)) << int(n);
    ASSERT_EQ(back.cmd_count, n);
    for (std::uint8_t i = 0; i < n; ++i) EXPECT_EQ(back.cmd[i], m.cmd[i]);
  }
}

TEST(Messages, DecodeRejectsShortAndOverlongPayloads) {
  const std::array<std::uint8_t, 40> zeros{};
  dc::NodeStatus ns;
  EXPECT_FALSE(dc::decode(std::span<const std::uint8_t>(zeros.data(), 6), ns));
  EXPECT_FALSE(dc::decode(std::span<const std::uint8_t>(zeros.data(), 8), ns));
  EXPECT_TRUE(dc::decode(std::span<const std::uint8_t>(zeros.data(), 7), ns));
  dc::RawCommand rc;
  EXPECT_FALSE(dc::decode(std::span<const std::uint8_t>(zeros.data(), 36), rc));  // 20 commands at most
  dc::EscStatus es;
  EXPECT_FALSE(dc::decode(std::span<const std::uint8_t>(zeros.data(), 13), es));
  dc::AhrsSolution ah;
  EXPECT_FALSE(dc::decode(std::span<const std::uint8_t>(zeros.data(), 10), ah));
  dc::AttitudeSetpoint sp;
  EXPECT_FALSE(dc::decode(std::span<const std::uint8_t>(zeros.data(), 8), sp));
}

TEST(Messages, AhrsSolutionRejectsCovarianceLengthAboveNine) {
  dc::AhrsSolution m;
  std::array<std::uint8_t, dc::AhrsSolution::kMaxBytes> buf{};
  std::size_t n = dc::encode(m, buf);
  ASSERT_GT(n, 0u);
  // The 4-bit orientation_covariance length follows 56 + 64 + 4 bits: bits 124..127.
  buf[15] = static_cast<std::uint8_t>(buf[15] | 0x0F);  // length 15 > 9
  dc::AhrsSolution back;
  EXPECT_FALSE(dc::decode(std::span<const std::uint8_t>(buf.data(), n), back));
}

// Round-trip property tests: random messages -> payload -> message, equal up to float16.
class RoundTrip : public ::testing::Test {
 protected:
  std::mt19937 rng{1234};
  float f16(float lo, float hi) {
    return dc::half_to_float(dc::float_to_half(std::uniform_real_distribution<float>(lo, hi)(rng)));
  }
  std::uint32_t u(std::uint32_t hi) { return std::uniform_int_distribution<std::uint32_t>(0, hi)(rng); }
  template <typename Msg>
  Msg round(const Msg& m) {
    std::array<std::uint8_t, Msg::kMaxBytes> buf{};
    const std::size_t n = dc::encode(m, buf);
    Msg back;
    EXPECT_TRUE(dc::decode(std::span<const std::uint8_t>(buf.data(), n), back));
    return back;
  }
};

TEST_F(RoundTrip, NodeStatus) {
  for (int i = 0; i < 1000; ++i) {
    dc::NodeStatus m;
    m.uptime_sec = u(0xFFFFFFFF);
    m.health = static_cast<std::uint8_t>(u(3));
    m.mode = static_cast<std::uint8_t>(u(7));
    m.sub_mode = static_cast<std::uint8_t>(u(7));
    m.vendor_specific_status_code = static_cast<std::uint16_t>(u(0xFFFF));
    const auto b = round(m);
    ASSERT_EQ(b.uptime_sec, m.uptime_sec);
    ASSERT_EQ(b.health, m.health);
    ASSERT_EQ(b.mode, m.mode);
    ASSERT_EQ(b.sub_mode, m.sub_mode);
    ASSERT_EQ(b.vendor_specific_status_code, m.vendor_specific_status_code);
  }
}

TEST_F(RoundTrip, EscStatus) {
  for (int i = 0; i < 1000; ++i) {
    dc::EscStatus m;
    m.error_count = u(0xFFFFFFFF);
    m.voltage = f16(0, 60);
    m.current = f16(-100, 100);
    m.temperature = f16(200, 400);
    m.rpm = static_cast<std::int32_t>(u(262143)) - 131072;
    m.power_rating_pct = static_cast<std::uint8_t>(u(127));
    m.esc_index = static_cast<std::uint8_t>(u(31));
    const auto b = round(m);
    ASSERT_EQ(b.error_count, m.error_count);
    ASSERT_EQ(b.voltage, m.voltage);
    ASSERT_EQ(b.current, m.current);
    ASSERT_EQ(b.temperature, m.temperature);
    ASSERT_EQ(b.rpm, m.rpm);
    ASSERT_EQ(b.power_rating_pct, m.power_rating_pct);
    ASSERT_EQ(b.esc_index, m.esc_index);
  }
}

TEST_F(RoundTrip, AhrsSolution) {
  for (int i = 0; i < 1000; ++i) {
    dc::AhrsSolution m;
    m.timestamp_usec = (static_cast<std::uint64_t>(u(0xFFFFFF)) << 32) | u(0xFFFFFFFF);
    for (auto& q : m.orientation_xyzw) q = f16(-1, 1);
    for (auto& w : m.angular_velocity) w = f16(-30, 30);
    for (auto& a : m.linear_acceleration) a = f16(-160, 160);
    for (auto* c : {&m.orientation_covariance, &m.angular_velocity_covariance, &m.linear_acceleration_covariance}) {
      c->count = static_cast<std::uint8_t>(u(9));
      for (std::size_t k = 0; k < c->count; ++k) c->v[k] = f16(0, 10);
    }
    const auto b = round(m);
    ASSERT_EQ(b.timestamp_usec, m.timestamp_usec);
    ASSERT_EQ(b.orientation_xyzw, m.orientation_xyzw);
    ASSERT_EQ(b.angular_velocity, m.angular_velocity);
    ASSERT_EQ(b.linear_acceleration, m.linear_acceleration);
    ASSERT_EQ(b.orientation_covariance.count, m.orientation_covariance.count);
    ASSERT_EQ(b.angular_velocity_covariance.count, m.angular_velocity_covariance.count);
    ASSERT_EQ(b.linear_acceleration_covariance.count, m.linear_acceleration_covariance.count);
    for (std::size_t k = 0; k < m.linear_acceleration_covariance.count; ++k) {
      ASSERT_EQ(b.linear_acceleration_covariance.v[k], m.linear_acceleration_covariance.v[k]);
    }
    for (std::size_t k = 0; k < m.orientation_covariance.count; ++k) {
      ASSERT_EQ(b.orientation_covariance.v[k], m.orientation_covariance.v[k]);
    }
  }
}

TEST_F(RoundTrip, AttitudeSetpoint) {
  for (int i = 0; i < 1000; ++i) {
    dc::AttitudeSetpoint m;
    m.armed = u(1) == 1;
    m.yaw_mode = static_cast<std::uint8_t>(u(1));
    m.roll = f16(-1, 1);
    m.pitch = f16(-1, 1);
    m.yaw = f16(-3.2F, 3.2F);
    m.thrust = f16(0, 1);
    const auto b = round(m);
    ASSERT_EQ(b.armed, m.armed);
    ASSERT_EQ(b.yaw_mode, m.yaw_mode);
    ASSERT_EQ(b.roll, m.roll);
    ASSERT_EQ(b.pitch, m.pitch);
    ASSERT_EQ(b.yaw, m.yaw);
    ASSERT_EQ(b.thrust, m.thrust);
  }
}

TEST(Candump, ParsesBareAndLoggedLines) {
  lfc::can::Frame f;
  ASSERT_EQ(dc::parse_frame_line("0004060A#0003A03FF7C020C0", f), nullptr);
  EXPECT_TRUE(f.extended);
  EXPECT_EQ(f.id, 0x0004060Au);
  EXPECT_EQ(f.len, 8);
  EXPECT_EQ(f.data[7], 0xC0);
  ASSERT_EQ(dc::parse_frame_line("(1702000000.123456) vcan0 1001550A#7856341200CDABC0\r", f), nullptr);
  EXPECT_EQ(f.stamp_ns, 1702000000123456000LL);
  EXPECT_EQ(f.id, 0x1001550Au);
  ASSERT_EQ(dc::parse_frame_line("123#DE.AD", f), nullptr);
  EXPECT_FALSE(f.extended);
  EXPECT_EQ(f.len, 2);
  ASSERT_EQ(dc::parse_frame_line("0004060A#", f), nullptr);
  EXPECT_EQ(f.len, 0);
}

TEST(Candump, RejectsMalformedLinesWithAReason) {
  lfc::can::Frame f;
  for (const char* bad : {"", "0004060A", "4060A#00", "0004060A#0", "0004060A#GG", "0004060A#001122334455667788",
                          "3FFFFFFF#00", "123##1122", "123#R", "(12.3 vcan0 123#00", "(abc) vcan0 123#00",
                          "(1.0) vcan0"}) {
    EXPECT_NE(dc::parse_frame_line(bad, f), nullptr) << "accepted '" << bad << "'";
  }
}

TEST(Candump, FormatsUpperCaseHex) {
  lfc::can::Frame f;
  f.id = 0x0004060A;
  f.len = 3;
  f.data[0] = 0x88;
  f.data[1] = 0x03;
  f.data[2] = 0x41;
  std::array<char, 32> out{};
  ASSERT_EQ(dc::format_frame(f, out), 15u);
  EXPECT_STREQ(out.data(), "0004060A#880341");
  std::array<char, 10> small{};
  EXPECT_EQ(dc::format_frame(f, small), 0u);
}

}  // namespace
