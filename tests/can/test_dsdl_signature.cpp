// DSDL v0 data type signatures computed from normalized definitions reproduce the published
// signatures of standard types, and the vendor type's constant matches its .uavcan file.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <stdexcept>

#include "lfc/can/dronecan/dsdl_signature.hpp"
#include "lfc/can/dronecan/messages.hpp"

namespace dc = lfc::dronecan;

namespace {

std::uint64_t signature(const char* name, const char* text, std::vector<std::uint64_t> nested = {}) {
  return dc::data_type_signature(dc::normalize_dsdl(name, text), nested);
}

// Field lines of the standard definitions (dronecan/DSDL), with some of their constants and
// comments to show they do not count.
constexpr const char* kNodeStatus = R"(
# Abstract node status information.
uint16 MAX_BROADCASTING_PERIOD_MS = 1000
uint32 uptime_sec
uint2 HEALTH_OK         = 0
uint2 health
uint3 mode
uint3 sub_mode
uint16 vendor_specific_status_code
)";
constexpr const char* kRawCommand = "int14[<=20] cmd   # negative: reverse\n";
constexpr const char* kEscStatus = R"(
uint32 error_count
float16 voltage       # Volt
float16 current       # Ampere
float16 temperature   # Kelvin
int18 rpm
uint7 power_rating_pct
uint5 esc_index
)";
constexpr const char* kTimestamp = "uint56 UNKNOWN = 0\ntruncated uint56 usec\n";
constexpr const char* kSolution = R"(
uavcan.Timestamp timestamp
float16[4] orientation_xyzw
void4
float16[<=9] orientation_covariance
float16[3] angular_velocity
void4
float16[<=9] angular_velocity_covariance
float16[3] linear_acceleration
float16[<=9] linear_acceleration_covariance
)";

TEST(DsdlSignature, NormalizedNodeStatusText) {
  const auto d = dc::normalize_dsdl("uavcan.protocol.NodeStatus", kNodeStatus);
  EXPECT_EQ(d.normalized,
            "uavcan.protocol.NodeStatus\nsaturated uint32 uptime_sec\nsaturated uint2 health\nsaturated uint3 mode\n"
            "saturated uint3 sub_mode\nsaturated uint16 vendor_specific_status_code");
}

TEST(DsdlSignature, ReproducesStandardSignatures) {
  EXPECT_EQ(signature("uavcan.protocol.NodeStatus", kNodeStatus), 0x0F0868D0C1A7C6F1ULL);
  EXPECT_EQ(signature("uavcan.equipment.esc.RawCommand", kRawCommand), 0x217F5C87D7EC951DULL);
  EXPECT_EQ(signature("uavcan.equipment.esc.Status", kEscStatus), 0xA9AF28AEA2FBB254ULL);
}

TEST(DsdlSignature, NestedTypeIsFoldedIn) {
  const std::uint64_t ts = signature("uavcan.Timestamp", kTimestamp);
  EXPECT_EQ(signature("uavcan.equipment.ahrs.Solution", kSolution, {ts}), 0x72A63A3C6F41FA9BULL);
  EXPECT_EQ(dc::normalize_dsdl("uavcan.equipment.ahrs.Solution", kSolution).nested,
            std::vector<std::string>{"uavcan.Timestamp"});
}

TEST(DsdlSignature, MessageConstantsMatchTheStandard) {
  EXPECT_EQ(dc::NodeStatus::kSignature, signature("uavcan.protocol.NodeStatus", kNodeStatus));
  EXPECT_EQ(dc::RawCommand::kSignature, signature("uavcan.equipment.esc.RawCommand", kRawCommand));
  EXPECT_EQ(dc::EscStatus::kSignature, signature("uavcan.equipment.esc.Status", kEscStatus));
}

TEST(DsdlSignature, VendorAttitudeSetpointConstantMatchesItsDefinitionFile) {
  std::ifstream f(LFC_DSDL_DIR "/lfc/20000.AttitudeSetpoint.uavcan");
  ASSERT_TRUE(f) << "cannot open " LFC_DSDL_DIR "/lfc/20000.AttitudeSetpoint.uavcan";
  std::stringstream ss;
  ss << f.rdbuf();
  const auto d = dc::normalize_dsdl("lfc.AttitudeSetpoint", ss.str());
  EXPECT_EQ(d.normalized,
            "lfc.AttitudeSetpoint\nsaturated bool armed\nsaturated uint2 yaw_mode\nvoid5\nsaturated float16 roll\n"
            "saturated float16 pitch\nsaturated float16 yaw\nsaturated float16 thrust");
  EXPECT_EQ(dc::data_type_signature(d, {}), dc::AttitudeSetpoint::kSignature)
      << std::hex << "file gives 0x" << dc::data_type_signature(d, {});
  EXPECT_EQ(dc::AttitudeSetpoint::kSignature, 0x85443CE79C447E07ULL);
  EXPECT_GE(dc::AttitudeSetpoint::kDtid, 20000);
  EXPECT_LE(dc::AttitudeSetpoint::kDtid, 21000);
}

TEST(DsdlSignature, BadDefinitionsNameTheLine) {
  try {
    (void)dc::normalize_dsdl("x.Y", "uint8 a\nuint8\n");
    FAIL() << "accepted a field without a name";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("x.Y:2:"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)dc::normalize_dsdl("x.Y", "uint8 a\n---\nuint8 b\n"), std::invalid_argument);
  EXPECT_THROW((void)dc::data_type_signature(dc::normalize_dsdl("x.Y", "a.B b\n"), {}), std::invalid_argument);
}

}  // namespace
