// Command validation: unknown kinds, NaN and out-of-range fields are rejected with a reason
// naming the field, the value and the range; well-formed commands pass.
#include "lfc/command/validator.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace lfc::command {
namespace {

CommandRequest make(CommandKind k) {
  CommandRequest c;
  c.kind = k;
  c.raw_kind = static_cast<std::uint8_t>(k);
  c.altitude_m = 1.0;
  c.trajectory.assign("circle");
  c.target_W_m = {0.5, -0.5, 1.0};
  c.speed_mps = 0.5;
  c.duration_s = 30;
  return c;
}

TEST(CommandValidator, AcceptsWellFormedCommandsOfEveryKind) {
  const CommandValidator v(CommandLimits{});
  FixedText<129> why;
  for (std::uint8_t k = 1; k <= 7; ++k) {
    EXPECT_TRUE(v.validate(make(static_cast<CommandKind>(k)), why)) << int(k) << ": " << why.view();
    EXPECT_TRUE(why.empty());
  }
}

TEST(CommandValidator, RejectsUnknownKindWithItsNumber) {
  const CommandValidator v(CommandLimits{});
  CommandRequest c = make(CommandKind::Unknown);
  c.raw_kind = 42;
  FixedText<129> why;
  EXPECT_FALSE(v.validate(c, why));
  EXPECT_EQ(why.view(), "unknown command kind 42 (known: 1 arm .. 7 kill)");
}

TEST(CommandValidator, RejectsOutOfRangeAndNanFields) {
  const CommandValidator v(CommandLimits{});
  FixedText<129> why;
  CommandRequest c = make(CommandKind::Takeoff);
  c.altitude_m = 7.5;
  EXPECT_FALSE(v.validate(c, why));
  EXPECT_EQ(why.view(), "altitude_m 7.5 is outside [0.2, 3]");
  c.altitude_m = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(v.validate(c, why));
  EXPECT_EQ(why.view(), "altitude_m nan is outside [0.2, 3]");

  c = make(CommandKind::StartTrajectory);
  c.target_W_m[1] = 9.0;
  EXPECT_FALSE(v.validate(c, why));
  EXPECT_EQ(why.view(), "target_m.y 9 is outside [-5, 5]");
  c = make(CommandKind::StartTrajectory);
  c.speed_mps = 0.0;
  EXPECT_FALSE(v.validate(c, why));
  EXPECT_EQ(why.view(), "speed_mps 0 is outside [0.001, 2]");
  c = make(CommandKind::StartTrajectory);
  c.duration_s = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(v.validate(c, why));
  EXPECT_EQ(why.view(), "duration_s inf is outside [0, 600]");
  c = make(CommandKind::StartTrajectory);
  c.trajectory.assign("");
  EXPECT_FALSE(v.validate(c, why));
  EXPECT_EQ(why.view(), "trajectory name is empty");
}

TEST(CommandValidator, NanInFieldsAKindDoesNotUseIsIgnored) {
  const CommandValidator v(CommandLimits{});
  CommandRequest c = make(CommandKind::Land);
  c.altitude_m = std::numeric_limits<double>::quiet_NaN();
  FixedText<129> why;
  EXPECT_TRUE(v.validate(c, why));
}

// Limits built in code (not from a file) are checked by the validator itself: each refusal names
// the field, as the file's check does.
TEST(CommandValidator, RefusesLimitsOutOfTheirRangesOrInconsistentNamingTheField) {
  const auto message = [](const CommandLimits& l) {
    try {
      const CommandValidator v(l);
      return std::string("accepted");
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
  };
  CommandLimits l;
  EXPECT_EQ(message(l), "accepted");
  l.max_speed_mps = -1.0;
  EXPECT_EQ(message(l).rfind("max_speed_mps: -1 is out of range", 0), 0u) << message(l);
  l = CommandLimits{};
  l.max_duration_s = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(message(l).rfind("max_duration_s: nan is out of range", 0), 0u) << message(l);
  l = CommandLimits{};
  l.min_altitude_m = 2.5;
  l.max_altitude_m = 1.0;
  EXPECT_EQ(message(l), "CommandValidator: min_altitude_m 2.5 is above max_altitude_m 1");
  l = CommandLimits{};
  l.arena_min_W_m = {-5.0, 6.0, 0.0};
  EXPECT_EQ(message(l), "CommandValidator: arena_min_W_m is not below arena_max_W_m on every axis");
}

TEST(CommandLimitsFromYaml, ChecksConsistency) {
  const auto ok = lfc::config::Section::load_string("max_altitude_m: 2.5\narena_min_W_m: [-2, -2, 0]\n", "c.yaml");
  const CommandLimits l = command_limits_from_section(ok);
  EXPECT_EQ(l.max_altitude_m, 2.5);
  EXPECT_EQ(l.arena_min_W_m[0], -2.0);
  const auto bad = lfc::config::Section::load_string("min_altitude_m: 3\nmax_altitude_m: 1\n", "c.yaml");
  try {
    (void)command_limits_from_section(bad);
    FAIL() << "expected ConfigError";
  } catch (const lfc::config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("min_altitude_m: must not exceed max_altitude_m"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace lfc::command
