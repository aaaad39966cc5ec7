// Torque-speed curve interpolation and motor validation.
#include "shuttle/planner/motor.h"

#include <cmath>

#include "absl/strings/str_cat.h"
#include "shuttle/base/field_error.h"
#include "shuttle/planner/units.h"

namespace shuttle::planner {
namespace {

// Bounds past which a value is no motor, only an overflow in waiting.
constexpr double kMaxCurveValue = 1e6;     // [rpm] and [N m]
constexpr double kMinSpeedStepRpm = 1e-3;  // [rpm] between points: keeps slopes finite

bool IsFiniteNonNegative(double v) { return std::isfinite(v) && v >= 0.0; }
// 0, or a magnitude a double can divide by without overflowing.
bool InCurveRange(double v) {
  return IsFiniteNonNegative(v) && v <= kMaxCurveValue && (v == 0.0 || v >= 1e-12);
}

}  // namespace

double TorqueSpeedCurve::TorqueAt(double speed_rad_s) const {
  const double rpm = RadPerSToRpm(std::fabs(speed_rad_s));
  if (points.empty() || rpm > points.back().speed_rpm) return 0.0;
  for (size_t i = 1; i < points.size(); ++i) {
    const CurvePoint& hi = points[i];
    if (rpm <= hi.speed_rpm) {
      const CurvePoint& lo = points[i - 1];
      const double s = (rpm - lo.speed_rpm) / (hi.speed_rpm - lo.speed_rpm);
      return lo.torque_n_m + s * (hi.torque_n_m - lo.torque_n_m);
    }
  }
  return points.front().torque_n_m;  // single point at 0 rpm, speed 0
}

double TorqueSpeedCurve::LastSpeedRadPerS() const {
  return points.empty() ? 0.0 : RpmToRadPerS(points.back().speed_rpm);
}

absl::Status TorqueSpeedCurve::Validate(const std::string& field) const {
  if (points.size() < 2) {
    return base::InvalidField(
        field,
        absl::StrCat("the curve has ", points.size(),
                     " point(s); it needs at least two (0 rpm and the speed where it ends)"));
  }
  if (points.size() > kMaxCurvePoints) {
    return base::InvalidField(
        field, absl::StrCat("the curve has ", points.size(), " points, more than the bound of ",
                            kMaxCurvePoints, " (a manufacturer's curve has a few dozen)"));
  }
  if (points.front().speed_rpm != 0.0) {
    return base::InvalidField(absl::StrCat(field, ".points[0].speed_rpm"), points.front().speed_rpm,
                              "the curve must start at 0 rpm");
  }
  for (size_t i = 0; i < points.size(); ++i) {
    const CurvePoint& p = points[i];
    const auto at = [&] { return absl::StrCat(field, ".points[", i, "]"); };
    if (!InCurveRange(p.speed_rpm)) {
      return base::InvalidField(absl::StrCat(at(), ".speed_rpm"), p.speed_rpm,
                                "must be 0 or in [1e-12, 1e6]");
    }
    if (!InCurveRange(p.torque_n_m)) {
      return base::InvalidField(absl::StrCat(at(), ".torque_n_m"), p.torque_n_m,
                                "must be 0 or in [1e-12, 1e6]");
    }
    if (i > 0 && !(p.speed_rpm >= points[i - 1].speed_rpm + kMinSpeedStepRpm)) {
      return base::InvalidField(absl::StrCat(at(), ".speed_rpm"), p.speed_rpm,
                                absl::StrCat("speeds must increase by at least ", kMinSpeedStepRpm,
                                             " rpm (previous ", points[i - 1].speed_rpm, ")"));
    }
  }
  if (!(points.front().torque_n_m > 0.0)) {
    return base::InvalidField(absl::StrCat(field, ".points[0].torque_n_m"),
                              points.front().torque_n_m,
                              "the motor must give torque at standstill");
  }
  return absl::OkStatus();
}

const TorqueSpeedCurve& MotorModel::Curve(TorqueLevel level) const {
  return level == TorqueLevel::kRated ? rated : peak;
}

absl::Status MotorModel::Validate() const {
  if (absl::Status s = peak.Validate("peak"); !s.ok()) return s;
  if (!rated.empty()) {
    if (absl::Status s = rated.Validate("rated"); !s.ok()) return s;
  }
  if (!(IsFiniteNonNegative(rotor_inertia_kg_m2) && rotor_inertia_kg_m2 <= 1e3)) {
    return base::InvalidField("rotor_inertia_kg_m2", rotor_inertia_kg_m2, "must be in [0, 1000]");
  }
  if (!(std::isfinite(max_speed_rpm) && max_speed_rpm >= 1.0 && max_speed_rpm <= kMaxCurveValue)) {
    return base::InvalidField("max_speed_rpm", max_speed_rpm, "must be in [1, 1e6]");
  }
  if (!(std::isfinite(encoder_counts_per_rev) && encoder_counts_per_rev >= 1.0 &&
        encoder_counts_per_rev <= 1e9)) {
    return base::InvalidField("encoder_counts_per_rev", encoder_counts_per_rev,
                              "must be in [1, 1e9]");
  }
  return absl::OkStatus();
}

const char* TorqueLevelName(TorqueLevel level) {
  return level == TorqueLevel::kRated ? "rated" : "peak";
}

}  // namespace shuttle::planner
