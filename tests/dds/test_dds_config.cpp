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

/// The ConfigError of `yaml`'s dds section ("" when it loads).
std::string dds_error(const std::string& yaml) {
  try {
    (void)DdsConfig::from_section(lfc::config::Section::load_string(yaml, "o.yaml").section("dds"));
  } catch (const lfc::config::ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(ObstacleConfigFromYaml, SourceBodyTimeoutAndBodiesWithTheirErrors) {
  const std::string body =
      "      - {topic: rt/vrpn_mocap/pole/pose, id: 3, shape: cylinder, radius_m: 0.35, height_m: 2.4,\n"
      "         detection_radius_m: 0.75, zone_gain_mps: [6, 6, 0], zone_extent_m: [0.18, 0.18, 0.18]}\n";
  const DdsConfig d = DdsConfig::defaults();
  EXPECT_EQ(d.obstacles.source, ObstacleSource::Both);
  EXPECT_EQ(d.obstacles.body_timeout_ms, 500.0);
  EXPECT_TRUE(d.obstacles.reads_array());
  EXPECT_FALSE(d.obstacles.reads_bodies());

  const auto s = lfc::config::Section::load_string(
      "dds:\n  obstacles:\n    source: bodies\n    body_timeout_ms: 300\n    bodies:\n" + body, "o.yaml");
  const DdsConfig c = DdsConfig::from_section(s.section("dds"));
  EXPECT_EQ(c.obstacles.source, ObstacleSource::Bodies);
  EXPECT_FALSE(c.obstacles.reads_array());
  EXPECT_TRUE(c.obstacles.reads_bodies());
  EXPECT_EQ(c.obstacles.body_timeout_ms, 300.0);
  ASSERT_EQ(c.obstacles.bodies.size(), 1u);
  EXPECT_EQ(c.obstacles.bodies[0].topic, "rt/vrpn_mocap/pole/pose");
  const Obstacle& o = c.obstacles.bodies[0].shape;
  EXPECT_EQ(o.id, 3u);
  EXPECT_EQ(o.height_m, 2.4);
  EXPECT_EQ(o.zone_gain_mps, (Vec3{6, 6, 0}));
  EXPECT_EQ(o.zone_extent_m, (Vec3{0.18, 0.18, 0.18}));

  const std::string unread =
      "dds:\n  obstacles:\n    source: array\n    bodies:\n" + body;
  EXPECT_EQ(dds_error(unread), "") << "bodies listed but not read: allowed (lfcd says so at start)";
  EXPECT_FALSE(DdsConfig::from_section(lfc::config::Section::load_string(unread, "o.yaml").section("dds"))
                   .obstacles.reads_bodies());

  EXPECT_NE(dds_error("dds:\n  obstacles:\n    source: bodies\n").find(
                "o.yaml:3: dds.obstacles.source: bodies, but dds.obstacles.bodies lists none"),
            std::string::npos)
      << dds_error("dds:\n  obstacles:\n    source: bodies\n");
  EXPECT_NE(dds_error("dds:\n  obstacles:\n    source: mocap\n").find("dds.obstacles.source"), std::string::npos);
  EXPECT_NE(dds_error("dds:\n  obstacles:\n    max_age_ms: 500\n").find("renamed body_timeout_ms"), std::string::npos);
  EXPECT_NE(dds_error("dds:\n  obstacles:\n    body_timeout_ms: 20000\n").find("dds.obstacles.body_timeout_ms"),
            std::string::npos);
  const std::string short_timeout = dds_error("dds:\n  mocap:\n    rate_nominal_hz: 10\n  obstacles:\n    body_timeout_ms: 100\n");
  EXPECT_NE(short_timeout.find("o.yaml:5: dds.obstacles.body_timeout_ms: must be at least two mocap periods (200 ms"),
            std::string::npos)
      << short_timeout;
  const std::string twice = dds_error("dds:\n  obstacles:\n    bodies:\n" + body + body);
  EXPECT_NE(twice.find("is another body's"), std::string::npos) << twice;
  std::string same_id = body;
  same_id.replace(same_id.find("pole/pose"), 9, "pole2/pose");
  EXPECT_NE(dds_error("dds:\n  obstacles:\n    bodies:\n" + body + same_id).find("dds.obstacles.bodies[1].id: 3 is another body's id too"),
            std::string::npos)
      << dds_error("dds:\n  obstacles:\n    bodies:\n" + body + same_id);
  std::string vehicle = body;
  vehicle.replace(vehicle.find("pole/pose"), 9, "lfc1/pose");
  EXPECT_NE(dds_error("dds:\n  obstacles:\n    bodies:\n" + vehicle).find("the vehicle's own pose topic"),
            std::string::npos);
}

}  // namespace
}  // namespace lfc::dds
