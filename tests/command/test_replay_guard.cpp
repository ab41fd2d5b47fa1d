// Replay guard: per client, request ids must increase and stamps lie within the window; a fixed
// table of clients whose stale entries are reused; every refusal with its reason.
#include "lfc/command/replay_guard.hpp"

#include "lfc/common/config.hpp"
#include "lfc/command/validator.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

namespace lfc::command {
namespace {

constexpr std::int64_t kNow = 1'800'000'000'000'000'000;  // CLOCK_REALTIME ns
constexpr std::int64_t kMs = 1'000'000;

struct Guard {
  ReplayGuard g{ReplayConfig{true, 2000}};
  FixedText<129> why;
  bool admit(std::uint64_t client, std::uint32_t id, std::int64_t stamp_ns = kNow, std::int64_t now_ns = kNow) {
    why = {};
    return g.admit(client, id, stamp_ns, now_ns, why);
  }
};

TEST(ReplayGuard, IncreasingIdsOfAClientAreAdmittedARepeatOrAnOlderIdIsRefused) {
  Guard t;
  // GIVEN client 0xab's command 7 admitted
  ASSERT_TRUE(t.admit(0xab, 7)) << t.why.view();
  // WHEN the same command arrives again THEN it is refused with the last accepted id
  EXPECT_FALSE(t.admit(0xab, 7));
  EXPECT_EQ(t.why.view(), "replayed or old request_id 7 from client 00000000000000ab (last accepted 7)");
  EXPECT_FALSE(t.admit(0xab, 3));
  EXPECT_EQ(t.why.view(), "replayed or old request_id 3 from client 00000000000000ab (last accepted 7)");
  // a newer id is admitted, and the refused ones left the last id alone
  EXPECT_TRUE(t.admit(0xab, 8));
  EXPECT_FALSE(t.admit(0xab, 8));
}

TEST(ReplayGuard, ClientsAreIndependent) {
  Guard t;
  ASSERT_TRUE(t.admit(1, 100));
  EXPECT_TRUE(t.admit(2, 5)) << "another client's ids are its own";
  EXPECT_TRUE(t.admit(1, 101));
  EXPECT_FALSE(t.admit(2, 5));
  EXPECT_EQ(t.g.clients(), 2u);
}

TEST(ReplayGuard, ACommandWithoutAClientIsRefused) {
  Guard t;
  EXPECT_FALSE(t.admit(0, 1));
  EXPECT_EQ(t.why.view(), "no client_id (a sender sets a non-zero client_id)");
}

TEST(ReplayGuard, AStampOutsideTheWindowEitherWayIsRefusedAndTheBoundsAreInside) {
  Guard t;
  EXPECT_TRUE(t.admit(1, 1, kNow - 2000 * kMs));
  EXPECT_TRUE(t.admit(1, 2, kNow + 2000 * kMs));
  EXPECT_FALSE(t.admit(1, 3, kNow - 2500 * kMs));
  EXPECT_EQ(t.why.view(), "stamp 2.500 s behind this vehicle's clock, outside the 2000 ms window (replay or unsynced clock)");
  EXPECT_FALSE(t.admit(1, 4, kNow + 2001 * kMs));
  EXPECT_EQ(t.why.view(), "stamp 2.001 s ahead of this vehicle's clock, outside the 2000 ms window (replay or unsynced clock)");
  // a refusal on the stamp does not consume the id
  EXPECT_TRUE(t.admit(1, 3));
}

TEST(ReplayGuard, AFullTableRefusesNewClientsUntilOneIsStaleThenReusesIt) {
  Guard t;
  for (std::uint64_t c = 1; c <= ReplayGuard::kMaxClients; ++c) ASSERT_TRUE(t.admit(c, 1, kNow + static_cast<std::int64_t>(c) * kMs));
  EXPECT_FALSE(t.admit(1000, 1));
  EXPECT_EQ(t.why.view(), "client table full (32 clients active within the 2000 ms window)");
  // WHEN the window has passed for client 1 only (the stalest) THEN the new client takes its slot
  const std::int64_t later = kNow + 1 * kMs + 2001 * kMs;
  EXPECT_TRUE(t.admit(1000, 1, later, later)) << t.why.view();
  EXPECT_EQ(t.g.clients(), ReplayGuard::kMaxClients);
  // client 2 is still remembered: its old id is refused
  EXPECT_FALSE(t.admit(2, 1, later, later));
  // client 1 is forgotten, and a recording of its command is refused on its stamp
  EXPECT_FALSE(t.admit(1, 1, kNow + 1 * kMs, later));
  EXPECT_NE(t.why.view().find("outside the 2000 ms window"), std::string_view::npos) << t.why.view();
}

TEST(ReplayGuard, DisabledAdmitsEverything) {
  ReplayGuard g(ReplayConfig{false, 2000});
  FixedText<129> why;
  EXPECT_TRUE(g.admit(0, 1, 0, kNow, why));
  EXPECT_TRUE(g.admit(0, 1, 0, kNow, why));
}

TEST(ReplayGuard, ABadWindowIsRefusedAtConstruction) {
  EXPECT_THROW(ReplayGuard(ReplayConfig{true, 0}), std::invalid_argument);
  EXPECT_THROW(ReplayGuard(ReplayConfig{true, 600001}), std::invalid_argument);
}

TEST(ReplayGuard, ConfigKeysAreReadFromTheCommandsSection) {
  const auto s = config::Section::load_string("replay_protection: false\nstamp_window_ms: 500\n", "t.yaml");
  const CommandLimits l = command_limits_from_section(s);
  EXPECT_FALSE(l.replay.enabled);
  EXPECT_DOUBLE_EQ(l.replay.stamp_window_ms, 500);
  const auto bad = config::Section::load_string("stamp_window_ms: 0\n", "t.yaml");
  try {
    (void)command_limits_from_section(bad);
    FAIL() << "stamp_window_ms 0 accepted";
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("stamp_window_ms: 0 is out of range (0, 600000]"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace lfc::command
