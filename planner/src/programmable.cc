// The bisections over plans and predictions that find what can be programmed.
#include "shuttle/planner/programmable.h"

#include <algorithm>
#include <cmath>

#include "shuttle/planner/vendor_cycle.h"

namespace shuttle::planner {
namespace {

double AngleOf(const StageModel& stage, int64_t counts) {
  return CountsToStroke(stage, counts) / stage.MetresPerRadian();
}

}  // namespace

absl::StatusOr<double> MaxProgrammableRateHz(const StageModel& stage,
                                             const TorqueEnvelope& envelope,
                                             const ServoOptions& options, double stroke_m) {
  absl::StatusOr<ServoPlan> plan = PlanMaxRate(stage, envelope, {stroke_m, options});
  if (!plan.ok()) return plan.status();
  return plan->prediction.predicted_cycle_hz;
}

absl::StatusOr<double> MaxProgrammableStrokeM(const StageModel& stage,
                                              const TorqueEnvelope& envelope,
                                              const ServoOptions& options, double cycle_hz) {
  // The max trajectory's stroke at the rate bounds it: its prediction adds
  // the drive's overhead and the dwell.
  absl::StatusOr<ServoPlan> longest = PlanStrokeForRate(stage, envelope, {cycle_hz, options});
  double hi = 0.0;
  if (longest.ok()) {
    hi = longest->stroke_m;
  } else if (longest.status().code() == absl::StatusCode::kOutOfRange && stage.travel_m > 0.0) {
    hi = stage.travel_m;  // the max trajectory at the rate runs past the travel
  } else {
    return 0.0;
  }
  const auto reaches = [&](double stroke_m) {
    absl::StatusOr<double> hz = MaxProgrammableRateHz(stage, envelope, options, stroke_m);
    // A stroke so short that its max rate is past the planner's bound
    // reaches any rate the planner takes.
    if (!hz.ok()) return hz.status().code() == absl::StatusCode::kInvalidArgument;
    return *hz >= cycle_hz;
  };
  return LongestStrokeReaching(stage, hi, reaches, 1e-6, 60);
}

double LongestStrokeReaching(const StageModel& stage, double hi_m,
                             const std::function<bool(double)>& reaches, double rel_tol,
                             int max_steps) {
  if (reaches(hi_m)) return hi_m;
  // Two encoder counts: the shortest stroke worth a plan.
  double lo = std::max(kMinStrokeM, 2.0 * CountsToStroke(stage, 1));
  double hi = hi_m;
  if (lo >= hi || !reaches(lo)) return 0.0;
  for (int i = 0; i < max_steps && hi - lo > rel_tol * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (reaches(mid) ? lo : hi) = mid;
  }
  return lo;
}

double ProfileMaxRateHz(const StageModel& stage, FixedRateRequest request) {
  double lo = std::max(kMinCycleHz, request.cycle_hz * 1e-3), hi = request.cycle_hz;
  const auto keeps = [&](double cycle_hz) {
    request.cycle_hz = cycle_hz;
    absl::StatusOr<FixedRatePlan> plan = PlanFixedRate(stage, request);
    return plan.ok() && plan->branch == Branch::kRealTorque;
  };
  if (!keeps(lo)) return 0.0;
  for (int i = 0; i < 40 && hi / lo - 1.0 > 1e-4; ++i) {
    const double mid = std::sqrt(lo * hi);
    (keeps(mid) ? lo : hi) = mid;
  }
  return lo;
}

double LagCounts(const StageModel& stage, const TorqueEnvelope& envelope,
                 const VendorSettings& settings, const VendorPrediction& prediction) {
  const double angle = AngleOf(stage, settings.distance_counts);
  const double counts_per_rad = static_cast<double>(settings.distance_counts) / angle;
  return MaxFollowingErrorRad(envelope, angle, settings, prediction) * counts_per_rad;
}

VendorPrediction PredictOnEnvelope(const StageModel& stage, const TorqueEnvelope& envelope,
                                   const VendorSettings& settings) {
  return PredictVendorCycle(envelope, AngleOf(stage, settings.distance_counts), settings);
}

VendorSettings TrackingLimitedSettings(const StageModel& stage, const TorqueEnvelope& envelope,
                                       const VendorSettings& followable,
                                       const VendorSettings& fastest, double limit_counts) {
  const auto between = [&](double lambda) {
    VendorSettings s = fastest;
    s.vel_limit_rpm =
        followable.vel_limit_rpm + lambda * (fastest.vel_limit_rpm - followable.vel_limit_rpm);
    s.acc_limit_rpm_s =
        followable.acc_limit_rpm_s + lambda * (fastest.acc_limit_rpm_s - followable.acc_limit_rpm_s);
    return RoundForDrive(s, stage.motor);
  };
  double lo = 0.0, hi = 1.0;
  for (int i = 0; i < 20; ++i) {  // lambda to 1e-6
    const double mid = 0.5 * (lo + hi);
    const VendorSettings s = between(mid);
    (LagCounts(stage, envelope, s, PredictOnEnvelope(stage, envelope, s)) <= limit_counts ? lo
                                                                                          : hi) =
        mid;
  }
  return between(lo);
}

}  // namespace shuttle::planner
