// DdsConfig: the dds section of lfcd.yaml, its mocap part read through lfc::mocap.
#include "lfc/dds/config.hpp"

#include <gtest/gtest.h>

#include <string>

namespace lfc::dds {
namespace {

using mocap::InputFrame;

TEST(MocapConfigFromYaml, ReadsKeysWithUnitsAndRejectsBadValues) {
  const auto s = lfc::config::Section::load_string(
      "dds:\n  domain_id: 7\n  mocap:\n    topic: rt/vrpn_mocap/cf1/pose\n    input_frame: ned\n"
      "    max_age_ms: 80\n    latency_compensation: false\n",
      "test.yaml");
  const DdsConfig c = DdsConfig::from_section(s.section("dds"));
  EXPECT_EQ(c.domain_id, 7);
  EXPECT_EQ(c.topics.mocap_pose, "rt/vrpn_mocap/cf1/pose");
  EXPECT_EQ(c.mocap.input_frame, InputFrame::Ned);
  EXPECT_EQ(c.mocap.max_age_ms, 80.0);
  EXPECT_FALSE(c.mocap.latency_compensation);
  EXPECT_EQ(c.mocap.rate_min_hz, 80.0);

  const auto bad = lfc::config::Section::load_string("dds:\n  mocap:\n    max_age_ms: 9000\n", "bad.yaml");
  try {
    (void)DdsConfig::from_section(bad.section("dds"));
    FAIL() << "expected ConfigError";
  } catch (const lfc::config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.yaml:3: dds.mocap.max_age_ms"), std::string::npos) << e.what();
  }
  const auto typo = lfc::config::Section::load_string("dds:\n  mocap:\n    max_age: 20\n", "typo.yaml");
  EXPECT_THROW((void)DdsConfig::from_section(typo.section("dds")), lfc::config::ConfigError);
  const auto topic = lfc::config::Section::load_string("dds:\n  mocap:\n    topic: /vrpn/pose\n", "t.yaml");
  EXPECT_THROW((void)DdsConfig::from_section(topic.section("dds")), lfc::config::ConfigError);
}

}  // namespace
}  // namespace lfc::dds
