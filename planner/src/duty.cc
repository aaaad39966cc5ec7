// The highest rate that holds a duty (duty.h).
#include "shuttle/planner/duty.h"

#include <cmath>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "shuttle/base/field_error.h"
#include "shuttle/base/status_macros.h"
#include "shuttle/planner/vendor_cycle.h"

namespace shuttle::planner {
namespace {

// Samples of the cycle the heating is checked on.
constexpr int kDutySamples = 400;
// The search's relative precision on the rate, and its lowest rate.
constexpr double kRatePrecision = 1e-4;
constexpr double kLowestOverCeiling = 0.1;

struct Trial {
  RateSettings settings;
  SampledTrajectory cycle;
  ThermalCheck thermal;
  bool holds = false;
};

}  // namespace

absl::StatusOr<DutyPlan> PlanForDuty(const StageModel& stage, const TorqueEnvelope& envelope,
                                     const DutyRequest& request) {
  if (!(request.duration_s > 0.0)) {  // NaN too
    return base::InvalidField("duration_s", request.duration_s, "must be > 0 (or continuous)");
  }
  SHUTTLE_RETURN_IF_ERROR(base::InField("settings", request.settings.Validate(stage)));
  SHUTTLE_RETURN_IF_ERROR(base::InField("thermal", request.thermal.Validate()));
  const double angle = CountsToStroke(stage, StrokeToCounts(stage, request.settings.stroke_m)) /
                       stage.MetresPerRadian();
  const auto trial = [&](double cycle_hz) -> absl::StatusOr<Trial> {
    RateSettingsRequest r = request.settings;
    r.cycle_hz = cycle_hz;
    Trial t;
    SHUTTLE_ASSIGN_OR_RETURN(t.settings, PlanSettingsForRate(stage, envelope, r));
    t.cycle = SampleVendorCycle(envelope, stage.MetresPerRadian(), angle, t.settings.settings,
                                t.settings.prediction, kDutySamples);
    SHUTTLE_ASSIGN_OR_RETURN(t.thermal, CheckThermal(stage.motor, t.cycle, request.thermal));
    t.holds = t.thermal.continuous || t.thermal.time_allowed_s >= request.duration_s;
    return t;
  };

  const double ceiling = request.settings.cycle_hz;
  SHUTTLE_ASSIGN_OR_RETURN(Trial hi, trial(ceiling));
  if (hi.holds) return DutyPlan{hi.settings, std::move(hi.cycle), hi.thermal, true};
  double lo_hz = ceiling * kLowestOverCeiling, hi_hz = ceiling;
  SHUTTLE_ASSIGN_OR_RETURN(Trial lo, trial(lo_hz));
  if (!lo.holds) {
    return absl::FailedPreconditionError(
        absl::StrFormat("duty: even at %.4g Hz the RMS torque %.3g N m is above the rated %.3g N m",
                        lo_hz, lo.thermal.rms_torque_n_m, lo.thermal.rated_torque_n_m));
  }
  // Holding fails as the rate rises: bisect on log(rate).
  while (hi_hz / lo_hz - 1.0 > kRatePrecision) {
    const double mid = std::sqrt(lo_hz * hi_hz);
    SHUTTLE_ASSIGN_OR_RETURN(Trial t, trial(mid));
    if (t.holds) {
      lo_hz = mid;
      lo = std::move(t);
    } else {
      hi_hz = mid;
    }
  }
  return DutyPlan{lo.settings, std::move(lo.cycle), lo.thermal, false};
}

}  // namespace shuttle::planner
