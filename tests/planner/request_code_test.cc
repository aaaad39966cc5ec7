// Requests printed as C++ (request_code.h): the text compiles back to the
// same request (the pasted blocks below are ToString's own output), doubles
// read back bit for bit, optionals appear only when set.
#include "shuttle/planner/request_code.h"

#include <limits>
#include <string>
#include <vector>

#include "absl/strings/numbers.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_split.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "shuttle/planner/duty.h"
#include "shuttle/planner/feasible_settings.h"
#include "shuttle/planner/full_planner.h"
#include "shuttle/planner/periodic_plan.h"
#include "shuttle/planner/rate_settings.h"
#include "shuttle/planner/reference_stage.h"
#include "shuttle/planner/servo_planner.h"
#include "shuttle/planner/time_optimal.h"

namespace shuttle {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using ::testing::StartsWith;

TEST(RequestCode, AFixedRateRequestPrintsTheCodeThatRebuildsIt) {
  planner::FixedRateRequest original;
  original.profile.shape = planner::ProfileShape::kQuintic;
  original.stroke_m = 0.1 + 0.2;  // not a short decimal
  original.cycle_hz = 3.0;
  original.options.mode = planner::PlannerMode::kPhysical;
  original.options.nodes = 400;
  // What ToString printed for `original`, pasted:
  planner::FixedRateRequest request;
  request.profile.shape = planner::ProfileShape::kQuintic;
  request.profile.ramp_fraction = 0.125;
  request.stroke_m = 0.30000000000000004;
  request.cycle_hz = 3;
  request.options.mode = planner::PlannerMode::kPhysical;
  request.options.envelope.level = planner::TorqueLevel::kPeak;
  request.options.envelope.friction = true;
  request.options.nodes = 400;
  EXPECT_EQ(request.ToString(), original.ToString());
  EXPECT_EQ(request.stroke_m, original.stroke_m);  // bit for bit
  EXPECT_THAT(original.ToString(), StartsWith("planner::FixedRateRequest request;\n"));
}

TEST(RequestCode, AFeasibleSettingsRequestPrintsItsSetTimingOnly) {
  planner::FeasibleSettingsRequest original;
  original.options.timing.ras_delay_ms = 5.5;
  original.options.planner.envelope.level = planner::TorqueLevel::kRated;
  original.round_for_drive = false;
  const std::string text = original.ToString();
  EXPECT_THAT(text, HasSubstr("request.options.timing.ras_delay_ms = 5.5;\n"));
  EXPECT_THAT(text, Not(HasSubstr("move_done_verify_ms")));  // unset: not printed
  EXPECT_THAT(text,
              HasSubstr("request.options.planner.envelope.level = planner::TorqueLevel::kRated;\n"));
  EXPECT_THAT(text, HasSubstr("request.round_for_drive = false;\n"));
  // Pasted:
  planner::FeasibleSettingsRequest request;
  request.stroke_m = 0.040000000000000001;
  request.options.planner.mode = planner::PlannerMode::kPaper;
  request.options.planner.envelope.level = planner::TorqueLevel::kRated;
  request.options.planner.envelope.friction = true;
  request.options.planner.nodes = 200;
  request.options.dwell_ms = 1;
  request.options.move_done_delay_ms = 0;
  request.options.timing.ras_delay_ms = 5.5;
  request.round_for_drive = false;
  EXPECT_EQ(request.ToString(), text);
}

TEST(RequestCode, AMaxRateRequestPrintsTheCodeThatRebuildsItAndPlansTheSame) {
  planner::MaxRateRequest original;
  original.stroke_m = 0.03;
  original.options.planner.mode = planner::PlannerMode::kPhysical;
  original.options.timing.ras_delay_ms = 4.5;
  // What ToString printed for `original`, pasted:
  planner::MaxRateRequest request;
  request.stroke_m = 0.029999999999999999;
  request.options.planner.mode = planner::PlannerMode::kPhysical;
  request.options.planner.envelope.level = planner::TorqueLevel::kPeak;
  request.options.planner.envelope.friction = true;
  request.options.planner.nodes = 200;
  request.options.dwell_ms = 1;
  request.options.move_done_delay_ms = 0;
  request.options.timing.ras_delay_ms = 4.5;
  EXPECT_EQ(request.ToString(), original.ToString());
  const planner::StageModel stage = planner::ReferenceStage();
  const auto a = planner::PlanMaxRate(stage, original);
  const auto b = planner::PlanMaxRate(stage, request);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(a->prediction.predicted_cycle_hz, b->prediction.predicted_cycle_hz);  // bit for bit
}

TEST(RequestCode, AStrokeForRateRequestPastesToo) {
  planner::StrokeForRateRequest original;
  original.cycle_hz = 2.5;
  original.options.planner.envelope.level = planner::TorqueLevel::kRated;
  // What ToString printed for `original`, pasted:
  planner::StrokeForRateRequest request;
  request.cycle_hz = 2.5;
  request.options.planner.mode = planner::PlannerMode::kPaper;
  request.options.planner.envelope.level = planner::TorqueLevel::kRated;
  request.options.planner.envelope.friction = true;
  request.options.planner.nodes = 200;
  request.options.dwell_ms = 1;
  request.options.move_done_delay_ms = 0;
  EXPECT_EQ(request.ToString(), original.ToString());
}

TEST(RequestCode, AContinuousDutyPastesToo) {
  const planner::DutyRequest original;  // continuous: an infinite duration
  // What ToString printed for `original`, pasted:
  planner::DutyRequest request;
  request.settings.stroke_m = 0.040000000000000001;
  request.settings.cycle_hz = 2;
  request.settings.options.dwell_ms = 1;
  request.settings.options.move_done_delay_ms = 0;
  request.duration_s = std::numeric_limits<double>::infinity();
  request.thermal.time_constant_s = 600;
  EXPECT_EQ(request.ToString(), original.ToString());
}

// Every printed double reads back as the value printed, for every request.
TEST(RequestCode, EveryRequestPrintsOneAssignmentPerLineThatReadsBack) {
  planner::RateSettingsRequest rate;
  rate.cycle_hz = 1.0 / 3.0;
  planner::DutyRequest duty;
  duty.settings.stroke_m = 0.07;
  planner::ServoOptions servo;
  servo.timing.per_move_overhead_ms = 2.25;
  const std::vector<std::string> texts = {planner::FixedRateRequest().ToString(),
                                          planner::PeriodicPlanRequest().ToString(),
                                          planner::TimeOptimalRequest().ToString(),
                                          planner::FeasibleSettingsRequest().ToString(),
                                          rate.ToString(),
                                          duty.ToString(),
                                          servo.ToString(),
                                          planner::MaxRateRequest().ToString(),
                                          planner::StrokeForRateRequest().ToString()};
  for (const std::string& text : texts) {
    const std::vector<std::string> lines = absl::StrSplit(text, '\n', absl::SkipEmpty());
    ASSERT_GE(lines.size(), 3u) << text;
    EXPECT_THAT(lines[0], StartsWith("planner::")) << text;
    for (size_t i = 1; i < lines.size(); ++i) {
      const std::string& line = lines[i];
      ASSERT_THAT(line, testing::EndsWith(";")) << line;
      const size_t eq = line.find(" = ");
      ASSERT_NE(eq, std::string::npos) << line;
      const std::string value = line.substr(eq + 3, line.size() - eq - 4);
      double parsed = 0.0;
      if (absl::SimpleAtod(value, &parsed)) {
        EXPECT_EQ(absl::StrFormat("%.17g", parsed), value) << line;  // printed exactly
      } else {
        EXPECT_THAT(value, testing::AnyOf(StartsWith("planner::"), "true", "false",
                                          StartsWith("std::numeric_limits<double>::")))
            << line;
      }
    }
  }
  EXPECT_THAT(rate.ToString(), HasSubstr("request.cycle_hz = 0.33333333333333331;\n"));
  // A continuous duty's duration is infinite: printed as code that compiles.
  EXPECT_THAT(duty.ToString(),
              HasSubstr("request.duration_s = std::numeric_limits<double>::infinity();\n"));
  EXPECT_THAT(servo.ToString(), StartsWith("planner::ServoOptions options;\n"));
  EXPECT_THAT(servo.ToString(), HasSubstr("options.timing.per_move_overhead_ms = 2.25;\n"));
}

}  // namespace
}  // namespace shuttle
