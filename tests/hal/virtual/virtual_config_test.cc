// Validation of VirtualAxisConfig: the defaults are valid, bad values are
// named in the message.
#include "shuttle/hal/virtual/virtual_config.h"

#include <cmath>
#include <string>

#include "gtest/gtest.h"

namespace shuttle::hal::virtual_stage {
namespace {

// Expects `config` to be refused with a message naming `field`.
void ExpectRefused(const VirtualAxisConfig& config, const std::string& field) {
  const absl::Status s = config.Validate();
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument) << field;
  EXPECT_NE(std::string(s.message()).find(field), std::string::npos) << s;
}

TEST(VirtualAxisConfig, DefaultsAreValidAndDescribeTheReferenceStage) {
  const VirtualAxisConfig config;
  EXPECT_TRUE(config.Validate().ok()) << config.Validate();
  EXPECT_EQ(config.stage.name, "reference");
  EXPECT_EQ(config.clock, ClockMode::kRealTime);
  EXPECT_GE(config.servo_rate_hz, 10000.0);
  EXPECT_EQ(config.telemetry_rate_hz, 1000.0);
  EXPECT_EQ(config.move_done_delay_ms, planner::kDefaultMoveDoneDelayMs);
}

TEST(VirtualAxisConfig, NamesTheBadField) {
  VirtualAxisConfig c;
  c.axis_name = "";
  ExpectRefused(c, "axis_name");
  c = {};
  c.servo_rate_hz = 500.0;
  ExpectRefused(c, "servo_rate_hz");
  c = {};
  c.telemetry_rate_hz = 20000.0;
  ExpectRefused(c, "telemetry_rate_hz");
  c = {};
  c.servo_bandwidth_hz = 1000.0;
  ExpectRefused(c, "servo_bandwidth_hz");
  c = {};
  c.tracking_limit_counts = 0.0;
  ExpectRefused(c, "tracking_limit_counts");
  c = {};
  c.max_vel_limit_rpm = 4000.0;
  ExpectRefused(c, "max_vel_limit_rpm");
  c = {};
  c.telemetry_buffer_samples = 1;
  ExpectRefused(c, "telemetry_buffer_samples");
  c = {};
  c.faults.lost_link_after_s = -1.0;
  ExpectRefused(c, "faults.lost_link_after_s");
  c = {};
  c.faults.extra_coulomb_n_m = -0.1;
  ExpectRefused(c, "faults.extra_coulomb_n_m");
  c = {};
  c.faults.position_noise_counts = NAN;
  ExpectRefused(c, "faults.position_noise_counts");
  c = {};
  c.stage.screw.lead_m = 0.0;
  EXPECT_FALSE(c.Validate().ok());
  c = {};
  c.torque_level = planner::TorqueLevel::kRated;
  EXPECT_TRUE(c.Validate().ok());  // the reference motor has a rated curve
}

}  // namespace
}  // namespace shuttle::hal::virtual_stage
