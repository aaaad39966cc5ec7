// Requests as C++: each planner request's ToString() prints the statements
// that rebuild it, to paste into a test as a reproducer (as Ruckig's
// InputParameter::to_string does), e.g.
//
//   planner::FixedRateRequest request;
//   request.profile.shape = planner::ProfileShape::kTrapezoidal;
//   request.stroke_m = 0.040000000000000001;
//   ...
//
// Every field is printed (defaults too, so a later change of a default
// cannot change a pasted case), doubles to 17 significant digits (they read
// back bit for bit; infinities and NaN as std::numeric_limits, so a
// continuous duty's infinite duration pastes too), optionals only when set.
#pragma once

#include <optional>
#include <string>

#include "absl/strings/string_view.h"
#include "shuttle/planner/drive_timing.h"
#include "shuttle/planner/envelope.h"
#include "shuttle/planner/planner_options.h"
#include "shuttle/planner/profile.h"

namespace shuttle::planner {

// Collects the assignments to one variable.
class RequestCode {
 public:
  // Starts with the declaration `planner::<type> <variable>;`.
  RequestCode(absl::string_view type, absl::string_view variable = "request");

  void Set(absl::string_view field, double value);
  void Set(absl::string_view field, int value);
  void Set(absl::string_view field, bool value);
  void Set(absl::string_view field, const std::optional<double>& value);  // only when set
  // `code` as written (an enumerator, say).
  void SetCode(absl::string_view field, absl::string_view code);

  void SetProfile(absl::string_view field, const ProfileSpec& profile);
  void SetEnvelope(absl::string_view field, const EnvelopeOptions& envelope);
  void SetPlannerOptions(absl::string_view field, const PlannerOptions& options);
  void SetTiming(absl::string_view field, const DriveTimingSettings& timing);

  const std::string& str() const { return code_; }

 private:
  std::string variable_;
  std::string code_;
};

}  // namespace shuttle::planner
