// The server config: defaults, typed parsing, the config's own stages,
// errors that name the key (and list the valid ones), the example in
// deploy/examples, and no crash on malformed YAML (a fuzzer finding).
#include "shuttle/server/config/config.h"

#include <cstdio>
#include <fstream>
#include <sstream>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "shuttle/hal/clearpath/clearpath_backend.h"
#include "shuttle/hal/virtual/virtual_backend.h"
#include "shuttle/planner/reference_stage.h"

namespace shuttle::server {
namespace {

// The virtual and ClearPath sections an axis entry's backend parsed.
const hal::virtual_stage::VirtualAxisConfig& Virtual(const AxisConfig& axis) {
  return dynamic_cast<const hal::virtual_stage::VirtualBackendConfig&>(*axis.backend_config)
      .config();
}
const hal::clearpath::ClearPathAxisConfig& ClearPath(const AxisConfig& axis) {
  return dynamic_cast<const hal::clearpath::ClearPathBackendConfig&>(*axis.backend_config)
      .config();
}

TEST(Config, EmptyMeansTheEmbeddedDefault) {
  const auto config = ParseServerConfig("");
  ASSERT_TRUE(config.ok()) << config.status();
  EXPECT_EQ(config->listen, "127.0.0.1:50051");
  ASSERT_EQ(config->axes.size(), 1u);
  EXPECT_EQ(config->axes[0].name, "axis0");
  EXPECT_EQ(config->axes[0].backend, "virtual");
  EXPECT_EQ(Virtual(config->axes[0]).clock, hal::virtual_stage::ClockMode::kRealTime);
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
  EXPECT_EQ(Virtual(config->axes[0]).clock, hal::virtual_stage::ClockMode::kAccelerated);
  EXPECT_DOUBLE_EQ(Virtual(config->axes[0]).servo_rate_hz, 20000);
  EXPECT_DOUBLE_EQ(Virtual(config->axes[0]).faults.extra_coulomb_n_m, 0.05);
  EXPECT_DOUBLE_EQ(*Virtual(config->axes[0]).faults.lost_link_after_s, 2.0);
  EXPECT_TRUE(Virtual(config->axes[0]).servo_tuned_to_plant);  // the default
  EXPECT_EQ(config->axes[1].backend, "clearpath");
  EXPECT_EQ(ClearPath(config->axes[1]).node_index, 1);
  EXPECT_EQ(config->axes[1].name, "right");  // the backend gets it when it opens the axis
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
  const hal::virtual_stage::VirtualAxisConfig& v = Virtual(config->axes[0]);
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
  const auto bad =
      ParseServerConfig("axes:\n  - name: a\n    virtual: {faults: {extra_inertia_kg_m2: -1}}\n");
  ASSERT_TRUE(bad.ok()) << bad.status();  // parsed; the axis refuses it when it is made
  const absl::Status refused = Virtual(bad->axes[0]).Validate();
  EXPECT_NE(refused.message().find("faults.extra_inertia_kg_m2"), std::string::npos) << refused;
}

TEST(Config, ErrorsNameTheKey) {
  const auto expect = [](const std::string& yaml, const std::string& fragment) {
    const auto config = ParseServerConfig(yaml);
    ASSERT_FALSE(config.ok()) << yaml;
    EXPECT_EQ(config.status().code(), absl::StatusCode::kInvalidArgument);
    EXPECT_NE(config.status().message().find(fragment), std::string::npos) << config.status();
  };
  expect("listne: 1\n", "top level: unknown key 'listne'");
  expect("axes:\n  - name: a\n    virtual: {servo_rate: 1}\n",
         "axes[0].virtual: unknown key 'servo_rate'");
  expect("axes:\n  - name: a\n    virtual: {servo_rate_hz: fast}\n",
         "axes[0].virtual.servo_rate_hz");
  expect("axes:\n  - name: a\n    backend: steam\n", "axes[0].backend");
  expect("axes:\n  - name: a\n  - name: a\n", "axes[1].name");
  expect("auth:\n  tokens: [{role: admin, token: 0123456789abcdef}]\n", "auth.tokens[0].role");
  expect("auth:\n  tokens: [{role: operate, token: short}]\n", "at least 16 characters");
  expect("axes: 3\n", "axes must be a list");
  expect("{", "not valid YAML");
  expect("stages:\n  s: {screw: {lead_m: 0}}\n", "config: stages.s.screw.lead_m = 0: must be in");
  expect("stages:\n  s: {load_kg: -1}\n", "config: stages.s.load_kg = -1");
  expect(
      "stages:\n  s:\n    motor: {peak: [{speed_rpm: 5, torque_n_m: 1}, "
      "{speed_rpm: 9, torque_n_m: 1}]}\n",
      "config: stages.s.motor.peak[0].speed_rpm = 5: the curve must start at 0 rpm");
  expect("stages:\n  s:\n    motor: {peak: [{speed_rpm: 0}]}\n",
         "stages.s.motor.peak[0]: needs both speed_rpm and torque_n_m");
  expect("stages:\n  s: {motor: {catalog_name: nope}}\n",
         "stages.s.motor.catalog_name: 'nope' is not a catalogue motor (known: "
         "teknic-clearpath-schp-3426.estimate");
  expect("motor_files: [/nonexistent/gone.csv]\nstages:\n  s: {motor: {catalog_name: gone}}\n",
         "stages.s.motor.catalog_name: motor file '/nonexistent/gone.csv' cannot be read");
  expect("stages:\n  reference: {platform_mass_kg: 3}\n", "stages.reference: the reference stage");
  expect("stages:\n  s: {}\naxes:\n  - name: a\n    stage: t\n",
         "axes[0].stage: 't' is not a configured stage (known: reference, s)");
}

// The metrics exposition is off unless an address is given; a bad address
// or timeout names its key and value.
TEST(Config, MetricsAreOffUnlessAnAddressIsGiven) {
  auto plain = ParseServerConfig("listen: 127.0.0.1:6000\n");
  ASSERT_TRUE(plain.ok()) << plain.status();
  EXPECT_EQ(plain->metrics.listen, "");
  auto on = ParseServerConfig("metrics: {listen: '0.0.0.0:9464', timeout_ms: 500}\n");
  ASSERT_TRUE(on.ok()) << on.status();
  EXPECT_EQ(on->metrics.listen, "0.0.0.0:9464");
  EXPECT_EQ(on->metrics.timeout_ms, 500);
  for (const auto& [yaml, why] : std::vector<std::pair<std::string, std::string>>{
           {"metrics: {listen: '9464'}\n", "metrics.listen = '9464': give HOST:PORT"},
           {"metrics: {listen: 'h:65536'}\n", "metrics.listen = 'h:65536': give HOST:PORT"},
           {"metrics: {listen: ':9464'}\n", "metrics.listen = ':9464'"},
           {"metrics: {listen: 'h:94x4'}\n", "metrics.listen = 'h:94x4'"},
           {"metrics: {timeout_ms: 50}\n", "metrics.timeout_ms"}}) {
    const auto config = ParseServerConfig(yaml);
    ASSERT_FALSE(config.ok()) << yaml;
    EXPECT_EQ(config.status().code(), absl::StatusCode::kInvalidArgument) << yaml;
    EXPECT_THAT(std::string(config.status().message()), ::testing::HasSubstr(why)) << yaml;
  }
}

// A misspelt key's message says where it is and lists the keys valid there,
// so the config can be fixed without reading config.cc.
TEST(Config, UnknownKeysListTheValidOnes) {
  const auto message = [](const std::string& yaml) {
    const auto config = ParseServerConfig(yaml);
    EXPECT_FALSE(config.ok()) << yaml;
    EXPECT_EQ(config.status().code(), absl::StatusCode::kInvalidArgument);
    return std::string(config.status().message());
  };
  EXPECT_EQ(message("listne: 127.0.0.1:6000\n"),
            "config: top level: unknown key 'listne'; valid keys: listen, run_db, motor_files, "
            "allow_insecure_remote, tls, auth, limits, keepalive, metrics, reflection, stages, "
            "axes");
  EXPECT_EQ(message("metrics: {listn: 127.0.0.1:9464}\n"),
            "config: metrics: unknown key 'listn'; valid keys: listen, timeout_ms");
  EXPECT_EQ(message("stages:\n  mystage:\n    leed_m: 0.01\n"),
            "config: stages.mystage: unknown key 'leed_m'; valid keys: motor, screw, "
            "platform_mass_kg, load_kg, coupling_inertia_kg_m2, rail_friction_coefficient, "
            "viscous_damping_n_m_s_per_rad, gravity_m_s2, torque_floor_n_m, travel_m, "
            "effective_inertia_kg_m2, coulomb_torque_n_m");
  EXPECT_EQ(message("stages:\n  mystage:\n    screw: {leed_m: 0.01}\n"),
            "config: stages.mystage.screw: unknown key 'leed_m'; valid keys: lead_m, diameter_m, "
            "length_m, density_kg_m3, inertia_kg_m2, efficiency");
  EXPECT_EQ(message("stages:\n  mystage:\n    motor: {max_speed: 4000}\n"),
            "config: stages.mystage.motor: unknown key 'max_speed'; valid keys: catalog_name, "
            "peak, rated, rotor_inertia_kg_m2, max_speed_rpm, encoder_counts_per_rev, notes");
  EXPECT_EQ(message("stages:\n  s:\n    motor: {peak: [{rpm: 0, torque_n_m: 1}]}\n"),
            "config: stages.s.motor.peak[0]: unknown key 'rpm'; valid keys: speed_rpm, torque_n_m");
  // Every other checked map names itself the same way.
  for (const auto& [yaml, where] : std::vector<std::pair<std::string, std::string>>{
           {"tls: {cert: a.pem}\n", "config: tls: unknown key 'cert'; valid keys: cert_file,"},
           {"limits: {streams: 3}\n", "config: limits: unknown key 'streams'; valid keys: "},
           {"keepalive: {time: 3}\n", "config: keepalive: unknown key 'time'; valid keys: "},
           {"auth: {token: x}\n", "config: auth: unknown key 'token'; valid keys: tokens, "},
           {"auth:\n  tokens: [{role: operate, tok: x}]\n",
            "config: auth.tokens[0]: unknown key 'tok'; valid keys: role, token, token_file"},
           {"auth:\n  client_identities: [{cn: x, role: observe}]\n",
            "config: auth.client_identities[0]: unknown key 'cn'; valid keys: role, common_name"},
           {"axes:\n  - nme: a\n", "config: axes[0]: unknown key 'nme'; valid keys: name, "},
           {"axes:\n  - name: a\n    virtual: {faults: {seeed: 1}}\n",
            "config: axes[0].virtual.faults: unknown key 'seeed'; valid keys: lost_link_after_s,"},
           {"axes:\n  - name: a\n    clearpath: {node: 1}\n",
            "config: axes[0].clearpath: unknown key 'node'; valid keys: port_path,"}}) {
    EXPECT_EQ(message(yaml).rfind(where, 0), 0u) << message(yaml);
  }
}

// A ClearPath axis takes its lead and travel from its stage: the config
// refuses them under clearpath: and says where they belong.
TEST(Config, TheLeadAndTravelOfAClearPathAxisAreItsStages) {
  for (const auto& [key, where] : std::vector<std::pair<std::string, std::string>>{
           {"lead_m", "screw: lead_m"}, {"travel_m", "stages: <name>: travel_m"}}) {
    const auto config = ParseServerConfig(absl::StrCat(
        "axes:\n  - name: a\n    backend: clearpath\n    clearpath: {", key, ": 0.01}\n"));
    ASSERT_FALSE(config.ok());
    EXPECT_TRUE(absl::IsInvalidArgument(config.status()));
    EXPECT_THAT(std::string(config.status().message()),
                ::testing::StartsWith(absl::StrCat("config: axes[0].clearpath.", key,
                                                   ": set on the "
                                                   "axis's stage")));
    EXPECT_THAT(std::string(config.status().message()), ::testing::HasSubstr(where));
  }
}

// A stage of the config is the reference stage with the keys it sets; its
// motor may be the reference's, a motor file's or its own curves.
TEST(Config, ParsesStages) {
  const std::string motor_file = ::testing::TempDir() + "config_test_motor.csv";
  {
    std::ofstream out(motor_file);
    out << "# a test motor\n#@ max_speed_rpm = 4500\n#@ rotor_inertia_kg_m2 = 1e-4\n"
           "rpm,peak_nm\n0,3.0\n4500,1.0\n";
  }
  const auto config = ParseServerConfig(R"(
motor_files: [)" + motor_file + R"(]
stages:
  heavier: {platform_mass_kg: 3.5}
  filed:
    motor: {catalog_name: config_test_motor, encoder_counts_per_rev: 8000}
  own:
    motor:
      peak: [{speed_rpm: 0, torque_n_m: 2}, {speed_rpm: 5000, torque_n_m: 1}]
      max_speed_rpm: 5000
axes:
  - name: a
    stage: own
)");
  ASSERT_TRUE(config.ok()) << config.status();
  ASSERT_EQ(config->stages.size(), 3u);
  const planner::StageModel reference = planner::ReferenceStage();
  const planner::StageModel& heavier = config->stages[0];
  EXPECT_EQ(heavier.name, "heavier");
  EXPECT_DOUBLE_EQ(heavier.platform_mass_kg, 3.5);
  EXPECT_DOUBLE_EQ(heavier.screw.lead_m, reference.screw.lead_m);
  EXPECT_EQ(heavier.motor.name, reference.motor.name);
  const planner::StageModel& filed = config->stages[1];
  EXPECT_EQ(filed.motor.name, "config_test_motor");
  EXPECT_DOUBLE_EQ(filed.motor.max_speed_rpm, 4500);
  EXPECT_DOUBLE_EQ(filed.motor.encoder_counts_per_rev, 8000);
  const planner::StageModel& own = config->stages[2];
  EXPECT_EQ(own.motor.name, "inline");
  EXPECT_DOUBLE_EQ(own.motor.max_speed_rpm, 5000);
  EXPECT_EQ(own.motor.peak.points.size(), 2u);
  // Its own peak curve: the reference motor's rated curve and caveats are not kept.
  EXPECT_TRUE(own.motor.rated.empty());
  EXPECT_TRUE(own.motor.notes.empty());
  EXPECT_EQ(config->axes[0].stage, "own");
  std::remove(motor_file.c_str());
}

// deploy/examples/custom-stage.yaml, the documented example, is a config
// shuttled accepts, and its virtual axis accepts its stage.
TEST(Config, CustomStageExampleIsAccepted) {
  const auto config =
      LoadServerConfig(std::string(SHUTTLE_SOURCE_DIR) + "/deploy/examples/custom-stage.yaml");
  ASSERT_TRUE(config.ok()) << config.status();
  ASSERT_EQ(config->stages.size(), 1u);
  const planner::StageModel& stage = config->stages[0];
  EXPECT_EQ(stage.name, "custom-10mm");
  EXPECT_DOUBLE_EQ(stage.screw.lead_m, 0.010);
  EXPECT_DOUBLE_EQ(stage.platform_mass_kg, 4.0);
  EXPECT_DOUBLE_EQ(stage.motor.max_speed_rpm, 4000);
  EXPECT_DOUBLE_EQ(stage.motor.peak.points.back().speed_rpm, 4000);
  EXPECT_DOUBLE_EQ(stage.motor.rated.points.front().torque_n_m, 1.6);
  ASSERT_EQ(config->axes.size(), 1u);
  EXPECT_EQ(config->axes[0].backend, "virtual");
  EXPECT_EQ(config->axes[0].stage, "custom-10mm");
  hal::virtual_stage::VirtualAxisConfig axis = Virtual(config->axes[0]);
  axis.stage = stage;
  const absl::Status valid = axis.Validate();
  EXPECT_TRUE(valid.ok()) << valid;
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
  for (const char* text :
       {"? [a, b]\n: 1\n", "axes: {a: 1}\n", "tls: [1, 2]\n", "axes:\n  - [1, 2]\n",
        "auth: {tokens: 7}\n", "stages: [1]\n", "stages: {s: 3}\n", "stages: {[a]: {}}\n",
        "stages: {s: {motor: {peak: 7}}}\n", "stages: {s: {motor: {peak: [[0, 1]]}}}\n"}) {
    EXPECT_FALSE(ParseServerConfig(text).ok()) << text;
  }
}

}  // namespace
}  // namespace shuttle::server
