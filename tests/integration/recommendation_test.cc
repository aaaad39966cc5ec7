// What a user can program, end to end against a real shuttled (accelerated
// virtual clock): settings for a target rate that the virtual stage (its
// own drive and servo, never the planner) runs at that rate; a rate the
// motor cannot reach refused OUT_OF_RANGE with what it can reach; the
// paper's shorter stroke only when asked; a recommendation on every plan;
// a continuous duty.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "absl/strings/str_format.h"
#include "google/protobuf/util/json_util.h"
#include "google/rpc/error_details.pb.h"
#include "gtest/gtest.h"
#include "server_process.h"
#include "shuttle/testing/readme_figures.h"
#include "shared_server_test.h"

namespace shuttle::testing {
namespace {

using std::chrono::system_clock;

class RecommendationTest : public SharedServerTest<RecommendationTest> {
 protected:
  static v1::PlanRequest FixedRate(double stroke_m, double cycle_hz, bool allow_shorter = false) {
    v1::PlanRequest r;
    r.mutable_fixed_rate()->set_stroke_m(stroke_m);
    r.mutable_fixed_rate()->set_cycle_hz(cycle_hz);
    r.mutable_fixed_rate()->set_allow_shorter_stroke(allow_shorter);
    r.set_omit_trajectory(true);
    return r;
  }
};

// The RateOutOfReach detail of a status, or false.
bool OutOfReachOf(const grpc::Status& status, v1::RateOutOfReach* out) {
  google::rpc::Status rich;
  if (!rich.ParseFromString(status.error_details())) return false;
  for (const google::protobuf::Any& any : rich.details()) {
    if (any.UnpackTo(out)) return true;
  }
  return false;
}

TEST_F(RecommendationTest, FixedRateGivesSettingsThatKeepTheRate) {
  v1::PlanResponse plan;
  ASSERT_TRUE(Plan(FixedRate(0.04, 2.0), &plan).ok());
  ASSERT_TRUE(plan.has_recommendation());
  const v1::Recommendation& r = plan.recommendation();
  EXPECT_EQ(r.kind(), v1::RECOMMENDATION_KIND_TARGET_RATE);
  const v1::VendorSettings& s = r.vendor_settings();
  EXPECT_EQ(s.distance_counts(), 51200);
  EXPECT_GT(s.vel_limit_rpm(), 0.0);
  EXPECT_LE(s.vel_limit_rpm(), 3000.0);
  EXPECT_GT(s.acc_limit_rpm_s(), 0.0);
  EXPECT_EQ(s.vel_limit_rpm(), std::floor(s.vel_limit_rpm()));  // as the drive takes it
  EXPECT_EQ(s.acc_limit_rpm_s(), std::floor(s.acc_limit_rpm_s()));
  EXPECT_NEAR(r.predicted_cycle_hz() / 2.0, 1.0, 0.005);
  EXPECT_LE(r.predicted_cycle_hz_low(), r.predicted_cycle_hz());
  EXPECT_GE(r.predicted_cycle_hz_high(), r.predicted_cycle_hz());
  EXPECT_FALSE(r.why().empty());
  // The plan's own settings are the recommendation's.
  EXPECT_EQ(plan.vendor_settings().SerializeAsString(), s.SerializeAsString());
  EXPECT_NEAR(plan.predicted_cycle_hz(), r.predicted_cycle_hz(), 1e-12);

  // The same prediction from a predict goal on those settings.
  v1::PlanRequest predict;
  *predict.mutable_predict()->mutable_vendor_settings() = s;
  v1::PlanResponse check;
  ASSERT_TRUE(Plan(predict, &check).ok());
  EXPECT_NEAR(check.predicted_cycle_hz(), r.predicted_cycle_hz(), 1e-9);
  EXPECT_EQ(check.followability().followable(), r.followable());
}

TEST_F(RecommendationTest, AFixedRateExecutesAtTheRate) {
  v1::ExecuteRequest run;
  *run.mutable_plan() = FixedRate(0.04, 2.0);
  run.set_cycles(10);
  v1::ExecuteSummary summary;
  ASSERT_TRUE(ExecuteToEnd(*stub_, run, 120, &summary).ok());
  ASSERT_EQ(summary.stop_reason(), v1::STOP_REASON_COMPLETED) << summary.detail();
  std::printf("2 Hz at 4 cm: measured %.4f Hz, predicted %.4f Hz (%+.3f %%)\n",
              summary.measured_cycle_hz(), summary.predicted_cycle_hz(),
              100.0 * summary.rate_error());
  EXPECT_NEAR(summary.measured_cycle_hz() / 2.0, 1.0, 0.03);
}

TEST_F(RecommendationTest, AnUnreachableRateIsRefusedWithWhatIsReachable) {
  v1::PlanResponse plan;
  const grpc::Status status = Plan(FixedRate(0.04, 3.0), &plan);
  ASSERT_EQ(status.error_code(), grpc::StatusCode::OUT_OF_RANGE) << status.error_message();
  EXPECT_EQ(BadRequestField(status), "fixed_rate.cycle_hz");
  v1::RateOutOfReach reach;
  ASSERT_TRUE(OutOfReachOf(status, &reach));
  EXPECT_EQ(reach.field(), "fixed_rate.cycle_hz");
  EXPECT_DOUBLE_EQ(reach.requested_cycle_hz(), 3.0);
  EXPECT_DOUBLE_EQ(reach.stroke_m(), 0.04);
  EXPECT_GT(reach.max_cycle_hz_at_stroke(), 1.0);
  EXPECT_LT(reach.max_cycle_hz_at_stroke(), 3.0);
  EXPECT_GT(reach.max_stroke_m_at_rate(), 0.005);
  EXPECT_LT(reach.max_stroke_m_at_rate(), 0.04);

  // The limits it names are reachable: just inside both, the plan succeeds.
  ASSERT_TRUE(Plan(FixedRate(0.04, 0.99 * reach.max_cycle_hz_at_stroke()), &plan).ok());
  EXPECT_NEAR(plan.recommendation().predicted_cycle_hz() / (0.99 * reach.max_cycle_hz_at_stroke()),
              1.0, 0.005);
  ASSERT_TRUE(Plan(FixedRate(0.99 * reach.max_stroke_m_at_rate(), 3.0), &plan).ok());
  EXPECT_NEAR(plan.recommendation().predicted_cycle_hz() / 3.0, 1.0, 0.005);

  // Far past it too (10 Hz at 4 cm once quietly gave 8.5 mm).
  EXPECT_EQ(Plan(FixedRate(0.04, 10.0), &plan).error_code(), grpc::StatusCode::OUT_OF_RANGE);
  // A triangular profile at 2 Hz needs more than the speed cap.
  v1::PlanRequest triangular = FixedRate(0.04, 2.0);
  triangular.mutable_fixed_rate()->set_profile(v1::PROFILE_SHAPE_TRIANGULAR);
  EXPECT_EQ(Plan(triangular, &plan).error_code(), grpc::StatusCode::OUT_OF_RANGE);
}

// Execute refuses the same way, with the same detail, and nothing moves.
TEST_F(RecommendationTest, ExecuteOfAnUnreachableRateIsRefusedWithTheDetail) {
  v1::ExecuteRequest run;
  *run.mutable_plan() = FixedRate(0.04, 3.0);
  run.set_cycles(2);
  v1::ExecuteSummary summary;
  const grpc::Status status = ExecuteToEnd(*stub_, run, 30, &summary);
  ASSERT_EQ(status.error_code(), grpc::StatusCode::OUT_OF_RANGE) << status.error_message();
  EXPECT_EQ(BadRequestField(status), "plan.fixed_rate.cycle_hz");
  v1::RateOutOfReach reach;
  ASSERT_TRUE(OutOfReachOf(status, &reach));
  EXPECT_GT(reach.max_cycle_hz_at_stroke(), 1.0);
  EXPECT_TRUE(summary.run_id().empty());
}

// A fine encoder: the shortest strokes are past the planner's 1000 Hz bound,
// which must count as reaching the rate, not as no stroke at all.
TEST_F(RecommendationTest, TheLongestStrokeIsFoundWithAFineEncoder) {
  v1::PlanRequest request = FixedRate(0.04, 3.0);
  request.mutable_stage()->mutable_motor()->set_encoder_counts_per_rev(65536);
  v1::PlanResponse plan;
  const grpc::Status status = Plan(request, &plan);
  ASSERT_EQ(status.error_code(), grpc::StatusCode::OUT_OF_RANGE) << status.error_message();
  v1::RateOutOfReach reach;
  ASSERT_TRUE(OutOfReachOf(status, &reach));
  EXPECT_GT(reach.max_stroke_m_at_rate(), 0.005);
  EXPECT_LT(reach.max_stroke_m_at_rate(), 0.04);
}

// A fixed rate whose settings would lag past the tracking limit is refused.
TEST_F(RecommendationTest, AFixedRateThatWouldTripTheTrackingLimitIsRefused) {
  v1::PlanRequest request = FixedRate(0.04, 2.3);
  v1::PlanResponse plan;
  ASSERT_TRUE(Plan(request, &plan).ok());
  request.mutable_options()->set_tracking_limit_counts(50);
  const grpc::Status status = Plan(request, &plan);
  ASSERT_EQ(status.error_code(), grpc::StatusCode::OUT_OF_RANGE) << status.error_message();
  EXPECT_NE(status.error_message().find("tracking limit of 50 counts"), std::string::npos)
      << status.error_message();
}

TEST_F(RecommendationTest, AShorterStrokeOnlyWhenAsked) {
  v1::PlanResponse plan;
  ASSERT_TRUE(Plan(FixedRate(0.04, 3.0, /*allow_shorter=*/true), &plan).ok());
  EXPECT_GT(plan.stroke_shortfall_m(), 0.0);
  const v1::Recommendation& r = plan.recommendation();
  EXPECT_DOUBLE_EQ(r.stroke_shortfall_m(), plan.stroke_shortfall_m());
  EXPECT_NEAR(r.stroke_m() + r.stroke_shortfall_m(), 0.04, 1e-6);
  EXPECT_EQ(r.why().rfind("stroke shortfall", 0), 0u) << r.why();
  EXPECT_NEAR(r.predicted_cycle_hz() / 3.0, 1.0, 0.005);
}

TEST_F(RecommendationTest, EveryGoalLeadsWithARecommendation) {
  v1::PlanRequest max_rate;
  max_rate.mutable_max_rate()->set_stroke_m(0.04);
  max_rate.set_omit_trajectory(true);
  v1::PlanResponse plan;
  ASSERT_TRUE(Plan(max_rate, &plan).ok());
  ASSERT_TRUE(plan.has_recommendation());
  // The reference settings lag the command (METHOD.md) but stay within the
  // tracking limit: they are the answer, and what the main job executes.
  EXPECT_EQ(plan.recommendation().kind(), v1::RECOMMENDATION_KIND_MAX_RATE);
  EXPECT_EQ(plan.recommendation().vendor_settings().SerializeAsString(),
            plan.vendor_settings().SerializeAsString());
  EXPECT_FALSE(plan.recommendation().followable());

  // A tracking limit below that lag gives slower settings between the
  // max-rate and the followable ones.
  max_rate.mutable_options()->set_tracking_limit_counts(1500);
  v1::PlanResponse tight;
  ASSERT_TRUE(Plan(max_rate, &tight).ok());
  EXPECT_EQ(tight.recommendation().kind(), v1::RECOMMENDATION_KIND_TRACKING)
      << tight.recommendation().why();
  EXPECT_LT(tight.recommendation().predicted_cycle_hz(),
            plan.recommendation().predicted_cycle_hz());
  EXPECT_GE(tight.recommendation().predicted_cycle_hz(),
            tight.feasible_settings().predicted_cycle_hz());

  v1::PlanRequest stroke_for_rate;
  stroke_for_rate.mutable_stroke_for_rate()->set_cycle_hz(2.0);
  stroke_for_rate.set_omit_trajectory(true);
  ASSERT_TRUE(Plan(stroke_for_rate, &plan).ok());
  EXPECT_TRUE(plan.has_recommendation());

  v1::PlanRequest predict;
  *predict.mutable_predict()->mutable_vendor_settings() =
      ReferenceSettingsMove(1).vendor_settings();
  ASSERT_TRUE(Plan(predict, &plan).ok());
  EXPECT_EQ(plan.recommendation().kind(), v1::RECOMMENDATION_KIND_PREDICT);

  max_rate.mutable_options()->set_tracking_limit_counts(-1);
  EXPECT_EQ(BadRequestField(Plan(max_rate, &plan)), "options.tracking_limit_counts");
}

// Every reason a Plan gives is a whole sentence (issue 25, item 3): for every
// goal over strokes, rates, a duty, a tight tracking limit and the paper's
// shorter stroke, each why, branch reason, binding and warning ends with a
// full stop and is not cut after a possessive or a colon (the thermal
// placeholder's sentence ended "set the motor's").
TEST_F(RecommendationTest, EveryReasonIsAWholeSentence) {
  std::vector<v1::PlanRequest> requests;
  for (double stroke_m : {0.015, 0.04, 0.1}) {
    v1::PlanRequest max_rate;
    max_rate.mutable_max_rate()->set_stroke_m(stroke_m);
    requests.push_back(max_rate);
    max_rate.mutable_options()->set_tracking_limit_counts(1500);
    requests.push_back(max_rate);
    max_rate.mutable_options()->clear_tracking_limit_counts();
    max_rate.mutable_max_rate()->mutable_duty()->set_continuous(true);
    requests.push_back(max_rate);
    for (double cycle_hz : {0.5, stroke_m < 0.05 ? 2.0 : 0.9}) {
      requests.push_back(FixedRate(stroke_m, cycle_hz));
    }
  }
  requests.push_back(FixedRate(0.08, 2.0, /*allow_shorter=*/true));
  for (double cycle_hz : {1.0, 3.0, 6.0}) {
    v1::PlanRequest stroke_for_rate;
    stroke_for_rate.mutable_stroke_for_rate()->set_cycle_hz(cycle_hz);
    requests.push_back(stroke_for_rate);
  }
  v1::PlanRequest predict;
  *predict.mutable_predict()->mutable_vendor_settings() =
      ReferenceSettingsMove(1).vendor_settings();
  requests.push_back(predict);
  int checked = 0;
  const auto whole = [&](const std::string& what, const std::string& text,
                         const v1::PlanRequest& request) {
    if (text.empty()) return;
    ++checked;
    EXPECT_EQ(text.back(), '.') << what << " of " << request.ShortDebugString() << ": " << text;
    for (const char* cut : {"'s.", ":.", ";.", ",."}) {
      EXPECT_EQ(text.find(cut), std::string::npos)
          << what << " cut off (" << cut << ") in " << request.ShortDebugString() << ": " << text;
    }
  };
  for (v1::PlanRequest& request : requests) {
    request.set_omit_trajectory(true);
    v1::PlanResponse plan;
    const grpc::Status status = Plan(request, &plan);
    ASSERT_TRUE(status.ok()) << request.ShortDebugString() << ": " << status.error_message();
    whole("recommendation.why", plan.recommendation().why(), request);
    whole("recommendation.binding.detail", plan.recommendation().binding().detail(), request);
    whole("branch_reason", plan.branch_reason(), request);
    whole("binding.detail", plan.binding().detail(), request);
    for (const std::string& warning : plan.warnings()) whole("warning", warning, request);
  }
  std::printf("%d reasons of %zu plans checked whole\n", checked, requests.size());
  EXPECT_GT(checked, 3 * static_cast<int>(requests.size()));
}

// Every setting the prediction counts is commanded (issue 25, item 8): the
// request's extra per-move delay reaches the axis. Through the CLI, the
// reference settings with --move-done-delay 50ms run 100 ms a cycle longer
// (two moves of 50 ms) than without, on the virtual stage's own clock, and
// measure what they were predicted to.
TEST(MoveDoneDelay, TheRequestsDelayIsWhatTheAxisRuns) {
  ServerProcess server({"--clock", "accelerated"});
  ASSERT_TRUE(server.started());
  const std::string cli = std::string(SHUTTLECTL_PATH) + " --target " + server.target() +
                          " --json execute --counts 51200 --vel-limit 3000rpm "
                          "--acc-limit 299880rpm/s --dwell 1ms --cycles 30";
  int code = -1;
  const std::string plain = RunCommand(cli + " 2>&1", &code);
  ASSERT_EQ(code, 0) << plain;
  const std::string delayed = RunCommand(cli + " --move-done-delay 50ms 2>&1", &code);
  ASSERT_EQ(code, 0) << delayed;
  const double plain_hz = std::stod(JsonValue(plain, "measured_cycle_hz"));
  const double delayed_hz = std::stod(JsonValue(delayed, "measured_cycle_hz"));
  const double predicted_hz = std::stod(JsonValue(delayed, "predicted_cycle_hz"));
  const double longer_ms = 1e3 * (1.0 / delayed_hz - 1.0 / plain_hz);
  std::printf("--move-done-delay 50ms: measured %.4f Hz (predicted %.4f Hz) against %.4f Hz "
              "without: each cycle %.2f ms longer (2 moves x 50 ms = 100 ms)\n",
              delayed_hz, predicted_hz, plain_hz, longer_ms);
  EXPECT_NEAR(longer_ms, 100.0, 2.0);
  EXPECT_NEAR(delayed_hz / predicted_hz, 1.0, 0.01);
}

// A fixed-rate Sweep agrees with Plan (issue 25, item 7), through the CLI: at
// 2 Hz the 8 cm point is refused with Plan's own refusal of 2 Hz at 8 cm
// (paper columns or all), unless --allow-shorter-stroke, which keeps the
// rate on a shorter stroke and says the stroke asked for and the shortfall.
TEST(SweepAgreesWithPlan, AFixedRatePointIsRefusedAsPlanRefusesIt) {
  ServerProcess server({"--clock", "accelerated"});
  ASSERT_TRUE(server.started());
  const std::string cli = std::string(SHUTTLECTL_PATH) + " --target " + server.target();
  int code = -1;
  const std::string plan = RunCommand(cli + " plan --stroke 8cm --rate 2hz 2>&1", &code);
  ASSERT_NE(code, 0) << plan;
  const std::string refusal = "the motor cannot keep 2 Hz at a stroke of 0.08 m";
  ASSERT_NE(plan.find(refusal), std::string::npos) << plan;
  const std::string at_most = plan.substr(plan.find("at most"), 30);
  const auto row = [](const std::string& csv, int index) {
    std::istringstream lines(csv);
    std::string line;
    while (std::getline(lines, line)) {
      if (line.rfind(std::to_string(index) + ",", 0) == 0) return line;
    }
    return std::string();
  };
  for (const std::string columns : {" --paper-columns-only", ""}) {
    const std::string sweep = RunCommand(
        cli + " sweep --strokes 4cm,8cm --rate 2hz --csv" + columns + " 2>/dev/null", &code);
    EXPECT_EQ(code, 5) << sweep;  // finished, some points failed
    EXPECT_EQ(row(sweep, 0).find("cannot keep"), std::string::npos) << sweep;
    EXPECT_NE(row(sweep, 1).find(refusal), std::string::npos) << columns << ": " << sweep;
    EXPECT_NE(row(sweep, 1).find(at_most), std::string::npos) << at_most << " in " << sweep;
  }
  const std::string kept = RunCommand(
      cli + " --json sweep --strokes 4cm,8cm --rate 2hz --allow-shorter-stroke 2>&1", &code);
  EXPECT_EQ(code, 0) << kept;
  const std::string second = kept.substr(kept.find("{\"index\":\"1\""));
  EXPECT_EQ(JsonValue(second, "requested_stroke_m"), "0.08") << second;
  const double shortfall_m = std::stod(JsonValue(second, "stroke_shortfall_m"));
  std::printf("2 Hz at 8 cm: refused as Plan refuses it (\"%s\"); with "
              "--allow-shorter-stroke, %.4f m short of it\n",
              at_most.c_str(), shortfall_m);
  EXPECT_GT(shortfall_m, 0.01);
  EXPECT_LT(shortfall_m, 0.08);
}

// The CLI's --json plan as the response it prints (a real JSON parse, the
// proto's own), failing the test when it is not one.
v1::PlanResponse ParsePlanJson(const std::string& json) {
  v1::PlanResponse plan;
  google::protobuf::util::JsonParseOptions options;
  options.ignore_unknown_fields = false;
  const auto status = google::protobuf::util::JsonStringToMessage(json, &plan, options);
  EXPECT_TRUE(status.ok()) << status.ToString() << " in " << json;
  return plan;
}

// Settings for every reachable rate (issue 25, item 1), through the CLI: the
// reference stage's 2.6 Hz at 4 cm (refused before: "the trapezoidal profile
// peaks at 3328 rpm") gets settings, and the virtual stage (its own drive
// and servo) runs them within 3 % of 2.6 Hz. Past the max-rate answer, the
// refusal states that answer's rate as its one max at the stroke.
TEST(AnswersAgree, AReachableRateGetsSettingsThatRunAtIt) {
  ServerProcess server({"--clock", "accelerated"});
  ASSERT_TRUE(server.started());
  const std::string cli = std::string(SHUTTLECTL_PATH) + " --target " + server.target();
  int code = -1;
  const std::string json = RunCommand(cli + " plan --stroke 4cm --rate 2.6hz --json", &code);
  ASSERT_EQ(code, 0) << json;
  const v1::PlanResponse plan = ParsePlanJson(json);
  const v1::Recommendation& r = plan.recommendation();
  EXPECT_NEAR(r.predicted_cycle_hz() / 2.6, 1.0, 0.005);
  EXPECT_EQ(r.vendor_settings().distance_counts(), 51200);
  const std::string run = RunCommand(
      cli + " --json execute --stroke 4cm --rate 2.6hz --cycles 30 2>&1", &code);
  ASSERT_EQ(code, 0) << run;
  const double measured_hz = std::stod(JsonValue(run, "measured_cycle_hz"));
  std::printf("2.6 Hz at 4 cm: %g rpm, %g rpm/s, %g ms dwell, predicted %.4f Hz, measured %.4f "
              "Hz on the virtual stage\n",
              r.vendor_settings().vel_limit_rpm(), r.vendor_settings().acc_limit_rpm_s(),
              r.vendor_settings().dwell_ms(), r.predicted_cycle_hz(), measured_hz);
  EXPECT_NEAR(measured_hz / 2.6, 1.0, 0.03);

  const v1::PlanResponse max =
      ParsePlanJson(RunCommand(cli + " plan --stroke 4cm --json", &code));
  ASSERT_EQ(code, 0);
  const std::string refusal = RunCommand(cli + " plan --stroke 4cm --rate 2.7hz 2>&1", &code);
  EXPECT_NE(code, 0) << refusal;
  const std::string at_most =
      absl::StrFormat("at most %.4g Hz at that stroke", max.recommendation().predicted_cycle_hz());
  EXPECT_NE(refusal.find(at_most), std::string::npos) << at_most << " in " << refusal;
}

// One number per quantity (issue 25, items 2 and 3), through the CLI's
// --json for every goal: the thermal report is the recommendation's own
// figures (the cycle the recommended settings run), the sentences quote
// those same figures, every why and warning ends with a full stop, the
// top-level trajectory is named, and a profile nobody asked for warns of
// nothing.
TEST(AnswersAgree, EveryGoalsJsonGivesOneValuePerQuantity) {
  ServerProcess server({"--clock", "accelerated"});
  ASSERT_TRUE(server.started());
  const std::string cli = std::string(SHUTTLECTL_PATH) + " --target " + server.target();
  const std::vector<std::string> goals = {
      "plan --stroke 4cm",
      "plan --stroke 4cm --tracking-limit 1500",
      "plan --stroke 4cm --duty continuous",
      "plan --stroke 4cm --rate 2hz",
      "plan --stroke 4cm --rate 2.6hz",
      "plan --stroke 8cm --rate 2hz --allow-shorter-stroke",
      "plan --stroke 4cm --rate 2hz --profile trapezoidal",
      "plan --rate 6hz",
      "plan --predict --counts 51200 --vel-limit 3000rpm --acc-limit 299880rpm/s --dwell 1ms",
  };
  for (const std::string& goal : goals) {
    SCOPED_TRACE(goal);
    int code = -1;
    const std::string json = RunCommand(cli + " " + goal + " --json --omit-trajectory", &code);
    ASSERT_EQ(code, 0) << json;
    const v1::PlanResponse plan = ParsePlanJson(json);
    ASSERT_TRUE(plan.has_recommendation());
    const v1::Recommendation& r = plan.recommendation();
    EXPECT_FALSE(plan.trajectory_name().empty());
    EXPECT_EQ(r.why().back(), '.') << r.why();
    for (const std::string& w : plan.warnings()) EXPECT_EQ(w.back(), '.') << w;
    ASSERT_TRUE(plan.has_thermal());
    EXPECT_EQ(plan.thermal().continuous(), r.thermal_continuous());
    if (!r.thermal_continuous()) {
      EXPECT_DOUBLE_EQ(plan.thermal().time_allowed_s(), r.thermal_time_allowed_s());
      const std::string seconds =
          absl::StrFormat("about %.0f s from cold", r.thermal_time_allowed_s());
      EXPECT_NE(r.why().find(seconds), std::string::npos) << seconds << " in " << r.why();
      for (const std::string& w : plan.warnings()) {
        if (w.rfind("thermal:", 0) == 0) {
          EXPECT_NE(w.find(absl::StrFormat("about %.0f s from cold", r.thermal_time_allowed_s())),
                    std::string::npos)
              << w;
        }
      }
    }
    // Nothing printed for what does not apply: a profile's figures beside
    // a plan that has none, a time allowed beside a continuous duty.
    const bool fixed_rate = plan.branch() == v1::BRANCH_REAL_TORQUE ||
                            plan.branch() == v1::BRANCH_MAX_TO_REAL;
    EXPECT_EQ(plan.has_rms_motor_torque_n_m(), fixed_rate);
    if (r.thermal_continuous()) {
      EXPECT_FALSE(r.has_thermal_time_allowed_s());
      EXPECT_FALSE(plan.thermal().has_time_allowed_s());
    }
    if (plan.has_followability() && plan.followability().followable()) {
      EXPECT_FALSE(plan.followability().has_first_failing_speed_rpm());
    }
    if (r.kind() == v1::RECOMMENDATION_KIND_TARGET_RATE) {
      for (const std::string& w : plan.warnings()) {
        EXPECT_EQ(w.rfind("the max trajectory", 0), std::string::npos)
            << "a warning about the max trajectory, which is not programmed: " << w;
      }
    }
    if (plan.binding().limit() == v1::LIMIT_SPEED_CAP) {
      EXPECT_TRUE(plan.reaches_speed_cap());
    }
    if (r.kind() == v1::RECOMMENDATION_KIND_DUTY) {
      for (const std::string& w : plan.warnings()) {
        EXPECT_EQ(w.rfind("the max trajectory", 0), std::string::npos)
            << "a warning about what the duty does not program: " << w;
      }
    }
    if (goal.find("--profile") == std::string::npos) {
      for (const std::string& w : plan.warnings()) {
        EXPECT_EQ(w.find("periodic"), std::string::npos) << "a profile nobody asked for: " << w;
      }
    }
    // What is programmed is the recommendation: the predicted rate beside
    // the settings at the top is theirs, or the trajectory says whose.
    if (r.vendor_settings().SerializeAsString() != plan.vendor_settings().SerializeAsString()) {
      const std::string& name = plan.trajectory_name();
      EXPECT_TRUE(name.find("not what is programmed") != std::string::npos ||
                  name.find("the recommendation what is programmed") != std::string::npos)
          << name;
    }
  }
}

// The README's answers (its "What to program" table) are the server's, at
// the precision printed (issue 25, item 9): a figure that drifts fails here.
TEST(AnswersAgree, TheReadmesAnswersAreTheServers) {
  ServerProcess server({"--clock", "accelerated"});
  ASSERT_TRUE(server.started());
  const std::string cli = std::string(SHUTTLECTL_PATH) + " --target " + server.target();
  const std::string readme = std::string(SHUTTLE_SOURCE_DIR) + "/README.md";
  const std::string marker = "The answers of this section, as `shuttlectl --json` gives them";
  // Within half a unit of the last digit printed.
  const auto printed = [](double figure, double value, double unit) {
    return std::fabs(figure - value) <= 0.5 * unit + 1e-12;
  };
  int rows = 0;
  for (const std::string command :
       {"plan --stroke 4cm", "plan --stroke 4cm --rate 2hz", "plan --stroke 4cm --rate 2.6hz",
        "plan --rate 6hz", "plan --stroke 8cm --rate 2hz --allow-shorter-stroke",
        "plan --stroke 4cm --duty continuous"}) {
    SCOPED_TRACE(command);
    const std::vector<double> row = ReadmeTableRow(readme, marker, "`" + command + "`");
    ASSERT_EQ(row.size(), 4u) << "README row of " << command;
    int code = -1;
    const std::string json = RunCommand(cli + " " + command + " --json --omit-trajectory", &code);
    ASSERT_EQ(code, 0) << json;
    const v1::Recommendation r = ParsePlanJson(json).recommendation();
    EXPECT_TRUE(printed(row[0], r.predicted_cycle_hz(), 1e-3)) << row[0] << " Hz in the README, "
                                                               << r.predicted_cycle_hz();
    EXPECT_TRUE(printed(row[1], r.stroke_m(), row[1] == 0.04 || row[1] == 0.08 ? 1e-6 : 1e-5))
        << row[1] << " m in the README, " << r.stroke_m();
    EXPECT_EQ(row[2], r.vendor_settings().vel_limit_rpm());
    EXPECT_EQ(row[3], r.vendor_settings().acc_limit_rpm_s());
    ++rows;
  }
  const std::vector<double> run = ReadmeTableRow(
      readme, marker, "`execute --stroke 4cm --rate 2.6hz --cycles 30`");
  ASSERT_EQ(run.size(), 1u);
  int code = -1;
  const std::string executed = RunCommand(
      cli + " --json execute --stroke 4cm --rate 2.6hz --cycles 30 2>&1", &code);
  ASSERT_EQ(code, 0) << executed;
  const double measured_hz = std::stod(JsonValue(executed, "measured_cycle_hz"));
  EXPECT_TRUE(printed(run[0], measured_hz, 1e-3)) << run[0] << " Hz in the README, measured "
                                                  << measured_hz;
  std::printf("%d README answers and one measured rate read back\n", rows);
}

// Assumptions in sight (issue 25, item 4), through the CLI: the reference
// plan lists the motor's estimated curves, the thermal placeholder, the
// default tracking limit and drive timing; a custom stage (--lead 10mm)
// lists the mechanical values it inherits; a plan for the axis takes the
// axis's tracking limit and timing, so those are not assumed. The text
// output prints them under the recommendation.
TEST(AnswersAgree, EveryPlanListsWhatItAssumed) {
  ServerProcess server({"--clock", "accelerated"});
  ASSERT_TRUE(server.started());
  const std::string cli = std::string(SHUTTLECTL_PATH) + " --target " + server.target();
  const auto assumed = [&](const std::string& args) {
    int code = -1;
    const std::string json = RunCommand(cli + " " + args + " --json --omit-trajectory", &code);
    EXPECT_EQ(code, 0) << json;
    std::vector<std::string> names;
    const v1::PlanResponse plan = ParsePlanJson(json);
    for (const v1::Assumption& a : plan.assumptions()) {
      EXPECT_FALSE(a.source().empty()) << a.name();
      names.push_back(a.name());
    }
    return names;
  };
  const auto has = [](const std::vector<std::string>& names, const std::string& name) {
    return std::find(names.begin(), names.end(), name) != names.end();
  };
  const std::vector<std::string> reference = assumed("plan --stroke 4cm --rate 2hz");
  for (const char* name : {"stage.motor.peak", "stage.motor.rated",
                           "options.thermal_time_constant_s", "options.tracking_limit_counts",
                           "options.ras_delay_ms"}) {
    EXPECT_TRUE(has(reference, name)) << name;
  }
  EXPECT_FALSE(has(reference, "stage.viscous_damping_n_m_s_per_rad"));
  const std::vector<std::string> custom = assumed("plan --stroke 4cm --rate 2hz --lead 10mm");
  EXPECT_TRUE(has(custom, "stage.viscous_damping_n_m_s_per_rad"));
  EXPECT_TRUE(has(custom, "stage.screw.efficiency"));
  EXPECT_TRUE(has(custom, "stage.motor.encoder_counts_per_rev"));
  // Given, they are no longer assumed.
  const std::vector<std::string> given = assumed(
      "plan --stroke 4cm --rate 2hz --lead 10mm --viscous-damping 0.0005 --screw-efficiency 90% "
      "--torque-floor 0.05Nm --coupling-inertia 1e-5 --encoder-counts 6400");
  for (const char* name : {"stage.viscous_damping_n_m_s_per_rad", "stage.screw.efficiency",
                           "stage.torque_floor_n_m", "stage.coupling_inertia_kg_m2",
                           "stage.motor.encoder_counts_per_rev"}) {
    EXPECT_FALSE(has(given, name)) << name;
  }
  EXPECT_TRUE(has(given, "stage.platform_mass_kg"));
  // A named stage with a load is that stage: nothing of it is assumed.
  const std::vector<std::string> loaded = assumed("plan --stage reference --load 40lb --stroke 4cm");
  EXPECT_FALSE(has(loaded, "stage.viscous_damping_n_m_s_per_rad"));
  EXPECT_TRUE(has(custom, "stage.screw.density_kg_m3"));
  const std::vector<std::string> axis = assumed("plan --axis axis0 --stroke 4cm --rate 2hz");
  EXPECT_FALSE(has(axis, "options.tracking_limit_counts"));
  EXPECT_FALSE(has(axis, "options.ras_delay_ms"));
  // The axis's drive timing is said to be the axis's.
  int axis_code = -1;
  const v1::PlanResponse on_axis = ParsePlanJson(RunCommand(
      cli + " plan --axis axis0 --stroke 4cm --rate 2hz --json --omit-trajectory", &axis_code));
  EXPECT_EQ(on_axis.drive_overhead().source().rfind("axis 'axis0': ", 0), 0u)
      << on_axis.drive_overhead().source();
  int code = -1;
  const std::string text = RunCommand(cli + " plan --stroke 4cm --rate 2hz --lead 10mm", &code);
  ASSERT_EQ(code, 0) << text;
  EXPECT_NE(text.find("stage.viscous_damping_n_m_s_per_rad = 0.01 N m s/rad (stage 'reference' "
                      "default"),
            std::string::npos)
      << text;
  std::printf("assumed by a plan on the reference stage: %zu values; on a custom stage: %zu; "
              "for the axis: %zu\n",
              reference.size(), custom.size(), axis.size());
}

// Typed sweep errors (issue 26, item 3), through the CLI's --json: a failed
// point carries a google.rpc.Status whose BadRequest names the Sweep
// request's own field (strokes_m[1], cycle_hz), a rate out of reach its
// RateOutOfReach beside it, and the error column the same message.
TEST(SweepAgreesWithPlan, AFailedPointCarriesItsStatusInTheSweepsTerms) {
  ServerProcess server({"--clock", "accelerated"});
  ASSERT_TRUE(server.started());
  const std::string cli = std::string(SHUTTLECTL_PATH) + " --target " + server.target();
  const auto point_of = [](const std::string& out, int index) {
    const std::string start = "{\"index\":\"" + std::to_string(index) + "\"";
    const size_t at = out.find(start);
    EXPECT_NE(at, std::string::npos) << out;
    v1::SweepPoint point;
    if (at == std::string::npos) return point;
    const std::string line = out.substr(at, out.find('\n', at) - at);
    const auto status = google::protobuf::util::JsonStringToMessage(line, &point);
    EXPECT_TRUE(status.ok()) << status.ToString() << " in " << line;
    return point;
  };
  const auto violation_of = [](const v1::SweepPoint& point) {
    for (const google::protobuf::Any& any : point.status().details()) {
      google::rpc::BadRequest bad;
      if (any.UnpackTo(&bad) && bad.field_violations_size() > 0) {
        return bad.field_violations(0).field();
      }
    }
    return std::string("(none)");
  };
  int code = -1;
  const std::string travel =
      RunCommand(cli + " --json sweep --strokes 4cm,40cm 2>/dev/null", &code);
  EXPECT_EQ(code, 5) << travel;
  const v1::SweepPoint past = point_of(travel, 1);
  EXPECT_EQ(past.status().code(), static_cast<int>(grpc::StatusCode::OUT_OF_RANGE));
  EXPECT_EQ(violation_of(past), "strokes_m[1]");
  EXPECT_EQ(past.error(), past.status().message());
  EXPECT_EQ(past.error().rfind("strokes_m[1] = 0.4", 0), 0u) << past.error();
  EXPECT_FALSE(point_of(travel, 0).has_status());

  const std::string rate =
      RunCommand(cli + " --json sweep --strokes 4cm,8cm --rate 2hz 2>/dev/null", &code);
  EXPECT_EQ(code, 5) << rate;
  const v1::SweepPoint refused = point_of(rate, 1);
  EXPECT_EQ(refused.status().code(), static_cast<int>(grpc::StatusCode::OUT_OF_RANGE));
  EXPECT_EQ(violation_of(refused), "cycle_hz");
  bool reach = false;
  for (const google::protobuf::Any& any : refused.status().details()) {
    v1::RateOutOfReach r;
    if (any.UnpackTo(&r)) reach = r.max_cycle_hz_at_stroke() > 1.0 && r.field() == "cycle_hz";
  }
  EXPECT_TRUE(reach) << refused.status().ShortDebugString();
  // A range's end point is its stop, not a rounding past it (0.1 + 2 x 0.1
  // past a 0.3 m travel), and a failure in it names the range.
  const std::string range =
      RunCommand(cli + " --json sweep --strokes 10cm:30cm:10cm 2>&1", &code);
  EXPECT_EQ(code, 0) << range;
  const std::string past_range =
      RunCommand(cli + " --json sweep --strokes 20cm:40cm:10cm 2>/dev/null", &code);
  EXPECT_EQ(violation_of(point_of(past_range, 2)), "stroke_range");
  const std::string csv =
      RunCommand(cli + " sweep --strokes 4cm,40cm --csv 2>/dev/null", &code);
  EXPECT_NE(csv.find("strokes_m[1] = 0.4"), std::string::npos) << csv;
  std::printf("a failed point: %s (%s)\n", past.error().substr(0, 60).c_str(),
              violation_of(past).c_str());
}

TEST_F(RecommendationTest, AContinuousDutyHoldsAndAFasterRateDoesNot) {
  v1::PlanRequest duty;
  duty.mutable_max_rate()->set_stroke_m(0.04);
  duty.mutable_max_rate()->mutable_duty()->set_continuous(true);
  duty.set_omit_trajectory(true);
  v1::PlanResponse plan;
  ASSERT_TRUE(Plan(duty, &plan).ok());
  const v1::Recommendation& r = plan.recommendation();
  EXPECT_EQ(r.kind(), v1::RECOMMENDATION_KIND_DUTY);
  EXPECT_TRUE(r.thermal_continuous());
  EXPECT_EQ(plan.binding().limit(), v1::LIMIT_THERMAL);
  // The plan's own thermal report is of that cycle, not the max rate's.
  EXPECT_TRUE(plan.thermal().continuous());
  EXPECT_EQ(plan.vendor_settings().SerializeAsString(), r.vendor_settings().SerializeAsString());
  const double held_hz = r.predicted_cycle_hz();

  // 2 % faster, with the gentlest settings for that rate, is not continuous.
  v1::PlanResponse faster;
  ASSERT_TRUE(Plan(FixedRate(0.04, 1.02 * held_hz), &faster).ok());
  EXPECT_FALSE(faster.recommendation().thermal_continuous());

  // A run of 10 minutes from cold allows more than an endless one.
  duty.mutable_max_rate()->mutable_duty()->set_continuous(false);
  duty.mutable_max_rate()->mutable_duty()->set_duration_s(600.0);
  v1::PlanResponse ten_minutes;
  ASSERT_TRUE(Plan(duty, &ten_minutes).ok());
  EXPECT_GT(ten_minutes.recommendation().predicted_cycle_hz(), held_hz);
  EXPECT_GE(ten_minutes.recommendation().thermal_time_allowed_s(), 600.0 * (1.0 - 1e-3));

  duty.mutable_max_rate()->mutable_duty()->set_duration_s(-5.0);
  EXPECT_EQ(BadRequestField(Plan(duty, &plan)), "max_rate.duty.duration_s");
}

// A custom stage from the shipped example config (10 mm lead, 4 kg
// platform, its own 4000 rpm motor): the virtual axis runs it at its own
// motor's speed, and describe gives the effective stage.
TEST(CustomStage, TheExampleConfigPlansAndRunsAtItsMotorsSpeed) {
  ServerProcess server({"--clock", "accelerated", "--config",
                        std::string(SHUTTLE_SOURCE_DIR) + "/deploy/examples/custom-stage.yaml"});
  ASSERT_TRUE(server.started());
  std::unique_ptr<v1::Motion::Stub> stub = server.Stub();
  {
    grpc::ClientContext ctx;
    v1::DescribeStageRequest request;
    v1::StageDescription description;
    ASSERT_TRUE(stub->DescribeStage(&ctx, request, &description).ok());
    EXPECT_DOUBLE_EQ(description.stage().screw().lead_m(), 0.010);
    EXPECT_DOUBLE_EQ(description.stage().platform_mass_kg(), 4.0);
    EXPECT_DOUBLE_EQ(description.stage().motor().max_speed_rpm(), 4000.0);
  }
  v1::PlanRequest plan;
  plan.mutable_max_rate()->set_stroke_m(0.1);
  plan.set_omit_trajectory(true);
  v1::PlanResponse planned;
  {
    grpc::ClientContext ctx;
    ASSERT_TRUE(stub->Plan(&ctx, plan, &planned).ok());
  }
  EXPECT_GT(planned.recommendation().vendor_settings().vel_limit_rpm(), 3000.0);
  v1::ExecuteRequest run;
  *run.mutable_plan() = plan;
  run.set_cycles(3);
  v1::ExecuteSummary summary;
  ASSERT_TRUE(ExecuteToEnd(*stub, run, 60, &summary).ok());
  ASSERT_EQ(summary.stop_reason(), v1::STOP_REASON_COMPLETED) << summary.detail();
  EXPECT_GT(summary.vendor_settings().vel_limit_rpm(), 3000.0);
  std::printf(
      "custom stage, 10 cm at the max rate: measured %.4f Hz, predicted %.4f Hz "
      "(%+.3f %%)\n",
      summary.measured_cycle_hz(), summary.predicted_cycle_hz(), 100.0 * summary.rate_error());
  EXPECT_NEAR(summary.rate_error(), 0.0, 0.03);
}

}  // namespace
}  // namespace shuttle::testing
