// The server config: defaults, typed parsing, errors that name the key, and
// no crash on malformed YAML (a fuzzer finding).
#include "config.h"

#include <fstream>
#include <sstream>

#include "gtest/gtest.h"

namespace shuttle::server {
namespace {

TEST(Config, EmptyMeansTheEmbeddedDefault) {
  const auto config = ParseServerConfig("");
  ASSERT_TRUE(config.ok()) << config.status();
  EXPECT_EQ(config->listen, "127.0.0.1:50051");
  ASSERT_EQ(config->axes.size(), 1u);
  EXPECT_EQ(config->axes[0].name, "axis0");
  EXPECT_EQ(config->axes[0].backend, "virtual");
  EXPECT_EQ(config->axes[0].virtual_config.clock, hal::virtual_stage::ClockMode::kRealTime);
}

TEST(Config, ParsesAxesFaultsTlsAndAuth) {
  const auto config = ParseServerConfig(R"(
listen: 127.0.0.1:6000
run_db: /tmp/x.db
tls: {cert_file: a.pem, key_file: a.key, client_ca_file: ca.pem}
auth:
  tokens: [{role: operate, token: 0123456789abcdef0123}]
  client_identities: [{common_name: bench-7, role: observe}]
axes:
  - name: left
    stage: reference
    load_kg: 18.1
    virtual: {clock: accelerated, servo_rate_hz: 20000, faults: {extra_coulomb_n_m: 0.05, lost_link_after_s: 2}}
  - name: right
    backend: clearpath
    clearpath: {port_path: /dev/ttyXRUSB0, node_index: 1}
)");
  ASSERT_TRUE(config.ok()) << config.status();
  ASSERT_EQ(config->axes.size(), 2u);
  EXPECT_DOUBLE_EQ(*config->axes[0].load_kg, 18.1);
  EXPECT_EQ(config->axes[0].virtual_config.clock, hal::virtual_stage::ClockMode::kAccelerated);
  EXPECT_DOUBLE_EQ(config->axes[0].virtual_config.servo_rate_hz, 20000);
  EXPECT_DOUBLE_EQ(config->axes[0].virtual_config.faults.extra_coulomb_n_m, 0.05);
  EXPECT_DOUBLE_EQ(*config->axes[0].virtual_config.faults.lost_link_after_s, 2.0);
  EXPECT_TRUE(config->axes[0].virtual_config.servo_tuned_to_plant);  // the default
  EXPECT_EQ(config->axes[1].clearpath_config.node_index, 1);
  EXPECT_EQ(config->axes[1].clearpath_config.axis_name, "right");
  EXPECT_EQ(config->tls.client_ca_file, "ca.pem");
  EXPECT_EQ(config->auth.tokens.size(), 1u);
  EXPECT_EQ(config->auth.client_identities.at("bench-7"), Role::kObserve);
}

// Every tunable of the virtual stage can be set from the config; the
// virtual stage's own validation (when shuttled makes the axis) names a bad one.
TEST(Config, ReadsEveryVirtualStageSetting) {
  const auto config = ParseServerConfig(R"(
axes:
  - name: a
    virtual:
      observer_bandwidth_hz: 500
      catch_up_brake_fraction: 0.9
      time_optimal_catch_up: false
      servo_tuned_to_plant: false
      in_position_window_counts: 30
      in_position_speed_rpm: 12
      tracking_limit_counts: 5000
      travel_margin_m: 0.002
      max_vel_limit_rpm: 2500
      faults: {extra_inertia_kg_m2: 6.0e-5}
)");
  ASSERT_TRUE(config.ok()) << config.status();
  const hal::virtual_stage::VirtualAxisConfig& v = config->axes[0].virtual_config;
  EXPECT_DOUBLE_EQ(v.observer_bandwidth_hz, 500);
  EXPECT_DOUBLE_EQ(v.catch_up_brake_fraction, 0.9);
  EXPECT_FALSE(v.time_optimal_catch_up);
  EXPECT_FALSE(v.servo_tuned_to_plant);
  EXPECT_DOUBLE_EQ(v.in_position_window_counts, 30);
  EXPECT_DOUBLE_EQ(v.in_position_speed_rpm, 12);
  EXPECT_DOUBLE_EQ(v.tracking_limit_counts, 5000);
  EXPECT_DOUBLE_EQ(v.travel_margin_m, 0.002);
  EXPECT_DOUBLE_EQ(v.max_vel_limit_rpm, 2500);
  EXPECT_DOUBLE_EQ(v.faults.extra_inertia_kg_m2, 6.0e-5);
  const auto bad = ParseServerConfig(
      "axes:\n  - name: a\n    virtual: {faults: {extra_inertia_kg_m2: -1}}\n");
  ASSERT_TRUE(bad.ok()) << bad.status();  // parsed; the axis refuses it when it is made
  const absl::Status refused = bad->axes[0].virtual_config.Validate();
  EXPECT_NE(refused.message().find("faults.extra_inertia_kg_m2"), std::string::npos) << refused;
}

TEST(Config, ErrorsNameTheKey) {
  const auto expect = [](const std::string& yaml, const std::string& fragment) {
    const auto config = ParseServerConfig(yaml);
    ASSERT_FALSE(config.ok()) << yaml;
    EXPECT_EQ(config.status().code(), absl::StatusCode::kInvalidArgument);
    EXPECT_NE(config.status().message().find(fragment), std::string::npos) << config.status();
  };
  expect("listne: 1\n", "listne: unknown key");
  expect("axes:\n  - name: a\n    virtual: {servo_rate: 1}\n", "axes[0].virtual.servo_rate");
  expect("axes:\n  - name: a\n    virtual: {servo_rate_hz: fast}\n", "axes[0].virtual.servo_rate_hz");
  expect("axes:\n  - name: a\n    backend: steam\n", "axes[0].backend");
  expect("axes:\n  - name: a\n  - name: a\n", "axes[1].name");
  expect("auth:\n  tokens: [{role: admin, token: 0123456789abcdef}]\n", "auth.tokens[0].role");
  expect("auth:\n  tokens: [{role: operate, token: short}]\n", "at least 16 characters");
  expect("axes: 3\n", "axes must be a list");
  expect("{", "not valid YAML");
}

TEST(Config, MalformedShapesAreErrorsNotCrashes) {
  // Found by the fuzzer (tests/fuzz/corpus/regression-config-map-key):
  // a map used as a key made yaml-cpp throw through the parser.
  std::ifstream in(std::string(SHUTTLE_SOURCE_DIR) + "/tests/fuzz/corpus/regression-config-map-key",
                   std::ios::binary);
  std::stringstream bytes;
  bytes << in.rdbuf();
  const std::string yaml = bytes.str().substr(1);  // the fuzzer's first byte picks the kind
  EXPECT_FALSE(ParseServerConfig(yaml).ok());
  for (const char* text : {"? [a, b]\n: 1\n", "axes: {a: 1}\n", "tls: [1, 2]\n",
                           "axes:\n  - [1, 2]\n", "auth: {tokens: 7}\n"}) {
    EXPECT_FALSE(ParseServerConfig(text).ok()) << text;
  }
}

}  // namespace
}  // namespace shuttle::server
