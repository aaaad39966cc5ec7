// Requests printed as the C++ that rebuilds them.
#include "shuttle/planner/request_code.h"

#include <cmath>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "shuttle/planner/duty.h"
#include "shuttle/planner/feasible_settings.h"
#include "shuttle/planner/full_planner.h"
#include "shuttle/planner/periodic_plan.h"
#include "shuttle/planner/rate_settings.h"
#include "shuttle/planner/servo_planner.h"
#include "shuttle/planner/time_optimal.h"

namespace shuttle::planner {
namespace {

const char* ShapeCode(ProfileShape shape) {
  switch (shape) {
    case ProfileShape::kTrapezoidal:
      return "planner::ProfileShape::kTrapezoidal";
    case ProfileShape::kTriangular:
      return "planner::ProfileShape::kTriangular";
    case ProfileShape::kQuintic:
      return "planner::ProfileShape::kQuintic";
    case ProfileShape::kSinusoidal:
      return "planner::ProfileShape::kSinusoidal";
    case ProfileShape::kCycloidal:
      return "planner::ProfileShape::kCycloidal";
  }
  return "planner::ProfileShape::kTrapezoidal";
}

const char* LevelCode(TorqueLevel level) {
  return level == TorqueLevel::kRated ? "planner::TorqueLevel::kRated"
                                      : "planner::TorqueLevel::kPeak";
}

const char* ModeCode(PlannerMode mode) {
  return mode == PlannerMode::kPhysical ? "planner::PlannerMode::kPhysical"
                                        : "planner::PlannerMode::kPaper";
}

std::string Join(absl::string_view field, absl::string_view member) {
  return absl::StrCat(field, field.empty() ? "" : ".", member);
}

// A servo request's options under `field` ("" at the top).
void SetServoOptions(RequestCode& code, absl::string_view field, const ServoOptions& options) {
  code.SetPlannerOptions(Join(field, "planner"), options.planner);
  code.Set(Join(field, "dwell_ms"), options.dwell_ms);
  code.Set(Join(field, "move_done_delay_ms"), options.move_done_delay_ms);
  code.SetTiming(Join(field, "timing"), options.timing);
}

// A rate-settings request's fields under `field` ("" at the top): shared by
// RateSettingsRequest and the duty request that embeds one.
void SetRateSettings(RequestCode& code, absl::string_view field,
                     const RateSettingsRequest& request) {
  code.Set(Join(field, "stroke_m"), request.stroke_m);
  code.Set(Join(field, "cycle_hz"), request.cycle_hz);
  SetServoOptions(code, Join(field, "options"), request.options);
}

}  // namespace

RequestCode::RequestCode(absl::string_view type, absl::string_view variable)
    : variable_(variable), code_(absl::StrCat("planner::", type, " ", variable, ";\n")) {}

void RequestCode::Set(absl::string_view field, double value) {
  if (std::isnan(value)) {
    SetCode(field, "std::numeric_limits<double>::quiet_NaN()");
  } else if (std::isinf(value)) {
    SetCode(field, value > 0 ? "std::numeric_limits<double>::infinity()"
                             : "-std::numeric_limits<double>::infinity()");
  } else {
    absl::StrAppendFormat(&code_, "%s.%s = %.17g;\n", variable_, field, value);
  }
}

void RequestCode::Set(absl::string_view field, int value) {
  absl::StrAppendFormat(&code_, "%s.%s = %d;\n", variable_, field, value);
}

void RequestCode::Set(absl::string_view field, bool value) {
  absl::StrAppendFormat(&code_, "%s.%s = %s;\n", variable_, field, value ? "true" : "false");
}

void RequestCode::Set(absl::string_view field, const std::optional<double>& value) {
  if (value.has_value()) Set(field, *value);
}

void RequestCode::SetCode(absl::string_view field, absl::string_view code) {
  absl::StrAppendFormat(&code_, "%s.%s = %s;\n", variable_, field, code);
}

void RequestCode::SetProfile(absl::string_view field, const ProfileSpec& profile) {
  SetCode(Join(field, "shape"), ShapeCode(profile.shape));
  Set(Join(field, "ramp_fraction"), profile.ramp_fraction);
}

void RequestCode::SetEnvelope(absl::string_view field, const EnvelopeOptions& envelope) {
  SetCode(Join(field, "level"), LevelCode(envelope.level));
  Set(Join(field, "friction"), envelope.friction);
}

void RequestCode::SetPlannerOptions(absl::string_view field, const PlannerOptions& options) {
  SetCode(Join(field, "mode"), ModeCode(options.mode));
  SetEnvelope(Join(field, "envelope"), options.envelope);
  Set(Join(field, "nodes"), options.nodes);
}

void RequestCode::SetTiming(absl::string_view field, const DriveTimingSettings& timing) {
  Set(Join(field, "ras_delay_ms"), timing.ras_delay_ms);
  Set(Join(field, "move_done_verify_ms"), timing.move_done_verify_ms);
  Set(Join(field, "in_range_window_counts"), timing.in_range_window_counts);
  Set(Join(field, "per_move_overhead_ms"), timing.per_move_overhead_ms);
  Set(Join(field, "overhead_correction_ms"), timing.overhead_correction_ms);
}

std::string FixedRateRequest::ToString() const {
  RequestCode code("FixedRateRequest");
  code.SetProfile("profile", profile);
  code.Set("stroke_m", stroke_m);
  code.Set("cycle_hz", cycle_hz);
  code.SetPlannerOptions("options", options);
  return code.str();
}

std::string ServoOptions::ToString() const {
  RequestCode code("ServoOptions", "options");
  SetServoOptions(code, "", *this);
  return code.str();
}

std::string MaxRateRequest::ToString() const {
  RequestCode code("MaxRateRequest");
  code.Set("stroke_m", stroke_m);
  SetServoOptions(code, "options", options);
  return code.str();
}

std::string StrokeForRateRequest::ToString() const {
  RequestCode code("StrokeForRateRequest");
  code.Set("cycle_hz", cycle_hz);
  SetServoOptions(code, "options", options);
  return code.str();
}

std::string PeriodicPlanRequest::ToString() const {
  RequestCode code("PeriodicPlanRequest");
  code.SetProfile("profile", profile);
  code.Set("cycle_hz", cycle_hz);
  code.Set("nodes", nodes);
  code.SetEnvelope("envelope", envelope);
  return code.str();
}

std::string TimeOptimalRequest::ToString() const {
  RequestCode code("TimeOptimalRequest");
  code.Set("stroke_m", stroke_m);
  code.Set("dwell_ms", dwell_ms);
  code.SetEnvelope("envelope", envelope);
  code.Set("paper_nodes", paper_nodes);
  return code.str();
}

std::string FeasibleSettingsRequest::ToString() const {
  RequestCode code("FeasibleSettingsRequest");
  code.Set("stroke_m", stroke_m);
  SetServoOptions(code, "options", options);
  code.Set("round_for_drive", round_for_drive);
  return code.str();
}

std::string RateSettingsRequest::ToString() const {
  RequestCode code("RateSettingsRequest");
  SetRateSettings(code, "", *this);
  return code.str();
}

std::string DutyRequest::ToString() const {
  RequestCode code("DutyRequest");
  SetRateSettings(code, "settings", settings);
  code.Set("duration_s", duration_s);
  code.Set("thermal.time_constant_s", thermal.time_constant_s);
  return code.str();
}

}  // namespace shuttle::planner
