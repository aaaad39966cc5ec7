// Builds the piecewise-affine torque envelope from the motor curve, friction
// and the torque floor.
#include "shuttle/planner/envelope.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"
#include "shuttle/base/field_error.h"
#include "shuttle/planner/units.h"

namespace shuttle::planner {
namespace {

// Appends `segment` unless it is empty.
void Append(AffineSegments& out, const AffineSegment& segment) {
  if (segment.speed_hi > segment.speed_lo) out.push_back(segment);
}

}  // namespace

absl::StatusOr<TorqueEnvelope> TorqueEnvelope::Create(const StageModel& stage,
                                                      const EnvelopeOptions& options) {
  const TorqueSpeedCurve& curve = stage.motor.Curve(options.level);
  if (curve.empty()) {
    return base::InvalidField("torque_level", TorqueLevelName(options.level),
                              absl::StrCat("motor '", stage.motor.name, "' has no ",
                                           TorqueLevelName(options.level), " curve"));
  }
  TorqueEnvelope env;
  env.inertia_kg_m2_ = stage.EffectiveInertia();
  env.speed_cap_rad_s_ = RpmToRadPerS(stage.motor.max_speed_rpm);
  env.coulomb_n_m_ = options.friction ? stage.CoulombTorque() : 0.0;
  env.viscous_ = options.friction ? stage.viscous_damping_n_m_s_per_rad : 0.0;
  env.floor_n_m_ = stage.torque_floor_n_m;
  const double cap = env.speed_cap_rad_s_;

  // The manufacturer's curve as affine pieces on [0, cap], zero past its end.
  const auto& pts = curve.points;
  for (size_t i = 0; i + 1 < pts.size(); ++i) {
    const double w0 = RpmToRadPerS(pts[i].speed_rpm);
    const double w1 = RpmToRadPerS(pts[i + 1].speed_rpm);
    if (w0 >= cap) break;
    const double slope = (pts[i + 1].torque_n_m - pts[i].torque_n_m) / (w1 - w0);
    Append(env.motor_, {w0, std::min(w1, cap), pts[i].torque_n_m - slope * w0, slope});
  }
  const double last = curve.LastSpeedRadPerS();
  if (pts.size() == 1) {
    // A single point: its torque at standstill only; zero at any speed.
    Append(env.motor_, {0.0, cap, 0.0, 0.0});
  } else if (last < cap) {
    Append(env.motor_, {last, cap, 0.0, 0.0});
  }

  // Drive: max(T_m - tau_c - b w, floor); split each piece where it meets the floor.
  const double inv_i = 1.0 / env.inertia_kg_m2_;
  const double tc = env.coulomb_n_m_;
  const double b = env.viscous_;
  const double floor = env.floor_n_m_;
  AffineSegments raw;  // T_m - tau_c - b w
  for (const AffineSegment& m : env.motor_) raw.push_back({m.speed_lo, m.speed_hi, m.c0 - tc, m.c1 - b});
  env.drive_ = ClampSegments(raw, floor, Clamp::kAtLeast, &env.floor_from_rad_s_);
  for (AffineSegment& d : env.drive_) {
    // Brake = T_m' + tau_c + b w = drive + 2 (tau_c + b w).
    env.brake_.push_back({d.speed_lo, d.speed_hi, (d.c0 + 2.0 * tc) * inv_i,
                          (d.c1 + 2.0 * b) * inv_i});
    d.c0 *= inv_i;
    d.c1 *= inv_i;
  }

  // The motor must break away on its own: the floor is a model of the
  // envelope at speed, not a torque that moves a stage the motor cannot.
  if (!(env.motor_.front().At(0.0) - tc > 0.0)) {
    return base::InvalidField(
        absl::StrCat("stage.motor.", TorqueLevelName(options.level), ".points[0].torque_n_m"),
        curve.points.front().torque_n_m,
        absl::StrCat("does not overcome the Coulomb friction of ", tc,
                     " N m at standstill, so no stroke can be reached at any rate"));
  }
  return env;
}

AffineSegments ClampSegments(const AffineSegments& segments, double level, Clamp kind,
                             double* first_clamped_rad_s) {
  AffineSegments out;
  double first = std::numeric_limits<double>::infinity();
  // True where the level, not the piece, sets the value.
  const auto clamped = [&](double v) { return kind == Clamp::kAtLeast ? v < level : v > level; };
  for (const AffineSegment& s : segments) {
    const AffineSegment flat{s.speed_lo, s.speed_hi, level, 0.0};
    const bool lo = clamped(s.At(s.speed_lo));
    const bool hi = clamped(s.At(s.speed_hi));
    if (lo == hi) {
      Append(out, lo ? flat : s);
      if (lo) first = std::min(first, s.speed_lo);
      continue;
    }
    const double cross = std::clamp((level - s.c0) / s.c1, s.speed_lo, s.speed_hi);
    AffineSegment before = lo ? flat : s;
    AffineSegment after = lo ? s : flat;
    before.speed_hi = cross;
    after.speed_lo = cross;
    Append(out, before);
    Append(out, after);
    first = std::min(first, lo ? s.speed_lo : cross);
  }
  if (first_clamped_rad_s != nullptr) *first_clamped_rad_s = first;
  return out;
}

const AffineSegment& TorqueEnvelope::SegmentAt(const AffineSegments& segments,
                                               double speed_rad_s) {
  const double w = std::fabs(speed_rad_s);
  for (const AffineSegment& s : segments) {
    if (w <= s.speed_hi) return s;
  }
  return segments.back();
}

double TorqueEnvelope::FrictionTorque(double speed_rad_s) const {
  if (speed_rad_s == 0.0) return 0.0;
  return std::copysign(coulomb_n_m_, speed_rad_s) + viscous_ * speed_rad_s;
}

double TorqueEnvelope::MotorTorque(double speed_rad_s) const {
  const double w = std::fabs(speed_rad_s);
  return DriveTorque(w) + coulomb_n_m_ + viscous_ * w;
}

double TorqueEnvelope::DriveTorque(double speed_rad_s) const {
  const double w = std::fabs(speed_rad_s);
  return std::max(SegmentAt(motor_, w).At(w) - coulomb_n_m_ - viscous_ * w, floor_n_m_);
}

double TorqueEnvelope::BrakeTorque(double speed_rad_s) const {
  const double w = std::fabs(speed_rad_s);
  return DriveTorque(w) + 2.0 * (coulomb_n_m_ + viscous_ * w);
}

bool TorqueEnvelope::FloorActive(double speed_rad_s) const {
  const double w = std::fabs(speed_rad_s);
  return SegmentAt(motor_, w).At(w) - coulomb_n_m_ - viscous_ * w < floor_n_m_;
}

}  // namespace shuttle::planner
