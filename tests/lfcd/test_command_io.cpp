// lfcd's command thread validates commands against the configuration's dds.commands section
// (limits, replay protection), not the built-in defaults.
#include "io/command_io.hpp"
#include "source_dir.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

namespace lfc::lfcd {
namespace {

TEST(CommandIo, ValidatesWithTheConfiguredCommandLimits) {
  DaemonConfig cfg = DaemonConfig::load(std::string(LFC_SOURCE_DIR) + "/config/lfcd.yaml");
  cfg.dds.domain_id = 10 + static_cast<int>(::getpid() % 200);
  cfg.dds.command_limits.max_altitude_m = 1.7;  // not the default 3.0
  cfg.dds.command_limits.arena_max_W_m = {2.0, 2.5, 2.0};
  cfg.dds.command_limits.replay.enabled = false;
  dds::load_qos_profiles(cfg.dds.qos_file);
  dds::Participant participant(cfg.dds.domain_id, cfg.dds.qos_file);
  CommandQueue commands;
  AnswerQueue answers;
  rt::LatestValue<ObstacleSet> obstacles;
  rt::LatestValue<OutputOverride> output_override;
  rt::Event wake_can;
  CommandIo io(participant, participant, cfg, commands, answers, obstacles, output_override, wake_can);
  EXPECT_EQ(io.command_limits().max_altitude_m, 1.7);
  EXPECT_EQ(io.command_limits().arena_max_W_m[1], 2.5);
  EXPECT_FALSE(io.command_limits().replay.enabled);
}

}  // namespace
}  // namespace lfc::lfcd
