// The values a Plan assumed (assumptions.h).
#include "shuttle/server/plan/assumptions.h"

#include <optional>
#include <string>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "shuttle/planner/drive_timing.h"

namespace shuttle::server {
namespace {

// Where a curve the plan uses comes from, when that is worth saying.
std::optional<std::string> CurveCaveat(const planner::MotorModel& motor,
                                       planner::CurveSource source) {
  switch (source) {
    case planner::CurveSource::kEstimate:
      return absl::StrCat("an estimate in the motor catalogue, not the maker's curve: see ",
                          motor.name, "'s notes");
    case planner::CurveSource::kUnstated:
      return absl::StrCat("the motor file ", motor.name,
                          " does not say whether its curve is measured, the maker's or an "
                          "estimate");
    default:
      return std::nullopt;
  }
}

}  // namespace

std::vector<Assumption> PlanAssumptions(const planner::StageModel& stage,
                                        const planner::ServoOptions& options,
                                        const ReportOptions& reports) {
  std::vector<Assumption> out;
  const planner::MotorModel& motor = stage.motor;
  if (std::optional<std::string> caveat = CurveCaveat(motor, motor.peak_source);
      caveat && !motor.peak.points.empty()) {
    out.push_back({"stage.motor.peak", motor.peak.points.front().torque_n_m, "N m at 0 rpm",
                   *caveat});
  }
  if (std::optional<std::string> caveat = CurveCaveat(motor, motor.rated_source);
      caveat && !motor.rated.points.empty()) {
    out.push_back({"stage.motor.rated", motor.rated.points.front().torque_n_m, "N m at 0 rpm",
                   absl::StrCat(*caveat, "; the thermal and duty figures rest on it")});
  }
  if (reports.thermal_placeholder) {
    out.push_back({"options.thermal_time_constant_s", reports.thermal.time_constant_s, "s",
                   "placeholder: the motor gives none; set the motor's thermal_time_constant_s "
                   "for a real thermal figure"});
  }
  if (absl::StartsWith(reports.energy_source, "placeholder")) {
    out.push_back({"options.motor_constant_n_m_per_sqrt_w",
                   reports.energy.motor_constant_n_m_per_sqrt_w, "N m/sqrt(W)",
                   "placeholder: the motor gives none; set the motor's "
                   "motor_constant_n_m_per_sqrt_w for a real electrical figure"});
  }
  if (reports.tracking_limit_source.empty()) {
    out.push_back({"options.tracking_limit_counts", reports.tracking_limit_counts, "counts",
                   "the planner's default, the virtual stage's: name the axis or give the "
                   "drive's limit"});
  }
  const planner::DriveTimingSettings& t = options.timing;
  if (!t.per_move_overhead_ms.has_value()) {
    if (!t.ras_delay_ms.has_value()) {
      out.push_back({"options.ras_delay_ms", planner::kDefaultRasDelayMs, "ms",
                     "drive timing default: set ClearView's RAS delay"});
    }
    if (!t.move_done_verify_ms.has_value()) {
      out.push_back({"options.move_done_verify_ms", planner::kDefaultMoveDoneVerifyMs, "ms",
                     "drive timing default: set the drive's Move Done verify time"});
    }
    if (!t.in_range_window_counts.has_value()) {
      out.push_back({"options.in_range_window_counts", planner::kDefaultInRangeWindowCounts,
                     "counts", "drive timing default: set the drive's In Range window"});
    }
  }
  return out;
}

}  // namespace shuttle::server
