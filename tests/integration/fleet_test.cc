// The fleet: three real shuttled processes on loopback, one sweep and one
// execute fanned out over them by shuttlectl --targets, with per-stage
// results; a dead stage is reported, not hidden.
#include <signal.h>
#include <sys/wait.h>

#include <cstdio>
#include <string>

#include "gtest/gtest.h"
#include "server_process.h"

namespace shuttle::testing {
namespace {

int Count(const std::string& text, const std::string& needle) {
  int count = 0;
  for (size_t at = text.find(needle); at != std::string::npos; at = text.find(needle, at + 1)) {
    ++count;
  }
  return count;
}

class Fleet : public ::testing::Test {
 protected:
  void SetUp() override {
    for (auto& s : stages_) ASSERT_TRUE(s.started());
    targets_ = stages_[0].target() + "," + stages_[1].target() + "," + stages_[2].target();
  }
  ServerProcess stages_[3];
  std::string targets_;
};

TEST_F(Fleet, SweepRunsOnEveryStage) {
  int rc = 0;
  const std::string csv = RunCommand(std::string(SHUTTLECTL_PATH) + " --targets " + targets_ +
                                  " sweep --strokes 1.5cm:4cm:0.5cm --loads 0,40lb --csv",
                              &rc);
  EXPECT_EQ(rc, 0) << csv;
  for (auto& s : stages_) EXPECT_EQ(Count(csv, s.target()), 12) << csv;  // 6 strokes x 2 loads
  EXPECT_NE(csv.find("stroke_m"), std::string::npos);
}

TEST_F(Fleet, ExecuteRunsOnEveryStageAndReportsEach) {
  int rc = 0;
  const std::string json =
      RunCommand(std::string(SHUTTLECTL_PATH) + " --targets " + targets_ +
              " execute --stroke 2cm --rate max --cycles 3 --json",
          &rc);
  EXPECT_EQ(rc, 0) << json;
  EXPECT_EQ(Count(json, "\"measured_cycle_hz\""), 3) << json;
  EXPECT_EQ(Count(json, "\"STOP_REASON_COMPLETED\""), 3) << json;
}

// A fleet file gives each stage its own request: three stages, three
// strokes and rates, one table and one exit code.
TEST_F(Fleet, AFleetFileRunsEachStageItsOwnRequest) {
  const std::string path = WriteTempConfig(
      "stages:\n"
      "  - name: rig-a\n    target: " +
      stages_[0].target() +
      "\n    stroke: 2cm\n"
      "    rate: max\n    cycles: 3\n"
      "  - name: rig-b\n    target: " +
      stages_[1].target() +
      "\n    stroke: 4cm\n"
      "    rate: 2hz\n    cycles: 4\n    load: 1kg\n"
      "  - name: rig-c\n    target: " +
      stages_[2].target() +
      "\n    stroke: 3cm\n"
      "    rate: 1.5hz\n    cycles: 2\n    dwell: 5ms\n");
  int rc = 0;
  const std::string json =
      RunCommand(std::string(SHUTTLECTL_PATH) + " --json fleet run " + path + " 2>/dev/null", &rc);
  EXPECT_EQ(rc, 0) << json;
  EXPECT_EQ(Count(json, "\"STOP_REASON_COMPLETED\""), 3) << json;
  EXPECT_NE(json.find("rig-b@" + stages_[1].target()), std::string::npos) << json;
  EXPECT_NE(json.find("\"requested_cycles\": 4"), std::string::npos) << json;
  EXPECT_NE(json.find("\"requested_cycles\": 2"), std::string::npos) << json;
  EXPECT_NE(json.find("\"dwell_ms\": 5,"), std::string::npos) << json;
}

// A fleet file starts detached runs on every stage (issue 24) and `fleet
// status` shows one table of their progress; a Stop ends them all.
TEST_F(Fleet, AFleetFileStartsDetachedRunsAndFleetStatusShowsTheirProgress) {
  std::string yaml = "stages:\n";
  for (int i = 0; i < 3; ++i) {
    yaml += "  - name: rig-" + std::to_string(i) + "\n    target: " + stages_[i].target() +
            "\n    stroke: 4cm\n    rate: 2hz\n    cycles: 1000000\n    detach: true\n"
            "    stop_if_rate_drift: 5%\n    max_duration: 72h\n";
  }
  const std::string path = WriteTempConfig(yaml);
  int rc = 0;
  const std::string started =
      RunCommand(std::string(SHUTTLECTL_PATH) + " --json fleet run " + path + " 2>/dev/null", &rc);
  EXPECT_EQ(rc, 0) << started;
  EXPECT_EQ(Count(started, "\"run_id\""), 3) << started;
  const std::string status =
      RunCommand(std::string(SHUTTLECTL_PATH) + " fleet status " + path + " 2>&1", &rc);
  EXPECT_EQ(rc, 0) << status;
  EXPECT_EQ(Count(status, " running "), 3) << status;
  for (int i = 0; i < 3; ++i) {
    EXPECT_NE(status.find("rig-" + std::to_string(i) + "@" + stages_[i].target()),
              std::string::npos)
        << status;
  }
  std::printf("%s", status.c_str());
  const std::string stopped = RunCommand(
      std::string(SHUTTLECTL_PATH) + " --targets " + targets_ + " stop 2>&1", &rc);
  EXPECT_EQ(rc, 0) << stopped;
}

// A stage that fails (an unreachable rate) never stops the others.
TEST_F(Fleet, AFailingStageInAFleetFileStopsNoOther) {
  const std::string path = WriteTempConfig(
      "stages:\n"
      "  - target: " +
      stages_[0].target() +
      "\n    stroke: 2cm\n    cycles: 3\n"
      "  - target: " +
      stages_[1].target() +
      "\n    stroke: 4cm\n    rate: 9hz\n"
      "    cycles: 3\n"
      "  - target: " +
      stages_[2].target() + "\n    stroke: 2cm\n    cycles: 3\n");
  int rc = 0;
  const std::string json =
      RunCommand(std::string(SHUTTLECTL_PATH) + " --json fleet run " + path + " 2>/dev/null", &rc);
  EXPECT_EQ(rc, 20 + static_cast<int>(grpc::StatusCode::OUT_OF_RANGE)) << json;
  EXPECT_EQ(Count(json, "\"STOP_REASON_COMPLETED\""), 2) << json;
  EXPECT_NE(json.find("OUT_OF_RANGE"), std::string::npos) << json;

  // A misspelt key is refused before anything moves, naming the valid ones.
  const std::string bad =
      WriteTempConfig("stages:\n  - target: " + stages_[0].target() + "\n    strok: 2cm\n");
  const std::string out =
      RunCommand(std::string(SHUTTLECTL_PATH) + " fleet run " + bad + " 2>&1", &rc);
  EXPECT_EQ(rc, 2) << out;
  EXPECT_NE(out.find("unknown key 'strok'; valid keys: name, target"), std::string::npos) << out;
}

TEST_F(Fleet, ADeadStageIsReportedNotHidden) {
  stages_[1].Signal(SIGKILL);
  stages_[1].Wait();
  int rc = 0;
  const std::string json = RunCommand(std::string(SHUTTLECTL_PATH) + " --targets " + targets_ +
                                   " plan --stroke 4cm --json 2>/dev/null",
                               &rc);
  EXPECT_NE(rc, 0) << json;
  EXPECT_EQ(Count(json, "\"branch\""), 2) << json;  // one per plan that came back
  EXPECT_NE(json.find("UNAVAILABLE"), std::string::npos) << json;
  EXPECT_NE(json.find(stages_[1].target()), std::string::npos) << json;
}

}  // namespace
}  // namespace shuttle::testing
