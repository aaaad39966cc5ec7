// Tests of ClearPathAxisConfig::Validate: defaults are valid, and every bad
// field is refused with a message naming the field and its value.
#include "shuttle/hal/clearpath/clearpath_config.h"

#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "gtest/gtest.h"

namespace shuttle::hal::clearpath {
namespace {

TEST(ClearPathConfigTest, DefaultsAreValid) {
  EXPECT_TRUE(ClearPathAxisConfig().Validate().ok()) << ClearPathAxisConfig().Validate();
}

TEST(ClearPathConfigTest, DriveTimingDefaultsAndRangeEnds) {
  ClearPathAxisConfig config;
  EXPECT_EQ(config.ras_delay_ms, 3.0);
  EXPECT_EQ(config.move_done_verify_ms, 10.0);
  EXPECT_EQ(config.in_range_window_counts, 10.0);
  EXPECT_EQ(config.move_done_delay_ms, 0.0);
  EXPECT_TRUE(config.read_jerk_limit_delay);
  // The ends of each range are valid.
  config.ras_delay_ms = 0.0;
  config.move_done_verify_ms = 0.0;
  config.in_range_window_counts = 1.0;
  EXPECT_TRUE(config.Validate().ok()) << config.Validate();
  config.ras_delay_ms = 60.0;
  config.move_done_verify_ms = 1000.0;
  config.in_range_window_counts = 100000.0;
  EXPECT_TRUE(config.Validate().ok()) << config.Validate();
}

struct BadCase {
  std::string expected;  // in the message: "field = value"
  std::function<void(ClearPathAxisConfig&)> spoil;
};

TEST(ClearPathConfigTest, EachBadFieldIsNamedWithItsValue) {
  const std::vector<BadCase> cases = {
      {"axis_name", [](ClearPathAxisConfig& c) { c.axis_name.clear(); }},
      {"port_index = -1", [](ClearPathAxisConfig& c) { c.port_index = -1; }},
      {"node_index = 16", [](ClearPathAxisConfig& c) { c.node_index = 16; }},
      {"lead_m = 0", [](ClearPathAxisConfig& c) { c.lead_m = 0.0; }},
      {"lead_m = nan", [](ClearPathAxisConfig& c) { c.lead_m = std::nan(""); }},
      {"travel_m = -0.1", [](ClearPathAxisConfig& c) { c.travel_m = -0.1; }},
      {"encoder_counts_per_rev = -1",
       [](ClearPathAxisConfig& c) { c.encoder_counts_per_rev = -1.0; }},
      {"max_vel_limit_rpm = 0", [](ClearPathAxisConfig& c) { c.max_vel_limit_rpm = 0.0; }},
      {"max_acc_limit_rpm_s = -5", [](ClearPathAxisConfig& c) { c.max_acc_limit_rpm_s = -5.0; }},
      {"peak_torque_n_m = 0", [](ClearPathAxisConfig& c) { c.peak_torque_n_m = 0.0; }},
      {"servo_rate_hz = -1", [](ClearPathAxisConfig& c) { c.servo_rate_hz = -1.0; }},
      {"telemetry_rate_hz = 0", [](ClearPathAxisConfig& c) { c.telemetry_rate_hz = 0.0; }},
      {"telemetry_rate_hz = 2000", [](ClearPathAxisConfig& c) { c.telemetry_rate_hz = 2000.0; }},
      {"move_done_poll_hz = 0", [](ClearPathAxisConfig& c) { c.move_done_poll_hz = 0.0; }},
      {"telemetry_buffer_samples = 0",
       [](ClearPathAxisConfig& c) { c.telemetry_buffer_samples = 0; }},
      {"move_done_timeout_factor = 0.5",
       [](ClearPathAxisConfig& c) { c.move_done_timeout_factor = 0.5; }},
      {"move_done_timeout_margin_ms = -1",
       [](ClearPathAxisConfig& c) { c.move_done_timeout_margin_ms = -1.0; }},
      {"move_done_delay_ms = -2", [](ClearPathAxisConfig& c) { c.move_done_delay_ms = -2.0; }},
      {"ras_delay_ms = -0.5", [](ClearPathAxisConfig& c) { c.ras_delay_ms = -0.5; }},
      {"ras_delay_ms = 61", [](ClearPathAxisConfig& c) { c.ras_delay_ms = 61.0; }},
      {"ras_delay_ms = nan", [](ClearPathAxisConfig& c) { c.ras_delay_ms = std::nan(""); }},
      {"move_done_verify_ms = -1", [](ClearPathAxisConfig& c) { c.move_done_verify_ms = -1.0; }},
      {"move_done_verify_ms = 1001",
       [](ClearPathAxisConfig& c) { c.move_done_verify_ms = 1001.0; }},
      {"in_range_window_counts = 0.5",
       [](ClearPathAxisConfig& c) { c.in_range_window_counts = 0.5; }},
      {"in_range_window_counts = 100001",
       [](ClearPathAxisConfig& c) { c.in_range_window_counts = 100001.0; }},
      {"in_range_window_counts = inf",
       [](ClearPathAxisConfig& c) {
         c.in_range_window_counts = std::numeric_limits<double>::infinity();
       }},
      {"enable_timeout_ms = 0", [](ClearPathAxisConfig& c) { c.enable_timeout_ms = 0.0; }},
      {"travel_tolerance_m = -0.001",
       [](ClearPathAxisConfig& c) { c.travel_tolerance_m = -0.001; }},
  };
  for (const BadCase& bad : cases) {
    ClearPathAxisConfig config;
    bad.spoil(config);
    const absl::Status status = config.Validate();
    EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument) << bad.expected;
    EXPECT_NE(std::string(status.message()).find(bad.expected), std::string::npos)
        << "expected '" << bad.expected << "' in: " << status.message();
  }
}

}  // namespace
}  // namespace shuttle::hal::clearpath
