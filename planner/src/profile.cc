// Closed forms of the desired profiles.
#include "shuttle/planner/profile.h"

#include <cmath>

#include "absl/strings/str_cat.h"
#include "shuttle/base/field_error.h"
#include "shuttle/planner/units.h"

namespace shuttle::planner {
namespace {

double RampFraction(const ProfileSpec& spec) {
  return spec.shape == ProfileShape::kTriangular ? 0.25 : spec.ramp_fraction;
}

// Trapezoid (ramp fraction r) at time t in [0, T].
Kinematics Trapezoid(double r, double stroke, double period, double t) {
  const double ramp = r * period;                     // [s]
  const double v_max = stroke / (period * (0.5 - r));  // [m/s]
  const double acc = v_max / ramp;                     // [m/s^2]
  const double half_ramp_distance = 0.5 * v_max * ramp;
  if (t < ramp) return {0.5 * acc * t * t, acc * t, acc};
  if (t < (0.5 - r) * period) {
    return {half_ramp_distance + v_max * (t - ramp), v_max, 0.0};
  }
  if (t < (0.5 + r) * period) {
    const double s = t - (0.5 - r) * period;
    return {stroke - half_ramp_distance + v_max * s - 0.5 * acc * s * s, v_max - acc * s, -acc};
  }
  if (t < (1.0 - r) * period) {
    return {stroke - half_ramp_distance - v_max * (t - (0.5 + r) * period), -v_max, 0.0};
  }
  const double s = t - (1.0 - r) * period;
  return {half_ramp_distance - v_max * s + 0.5 * acc * s * s, -v_max + acc * s, acc};
}

// Normalised stroke shape s(u), s'(u), s''(u) on u in [0, 1].
struct Shape {
  double s, ds, dds;
};

Shape Quintic(double u) {
  const double u2 = u * u;
  const double u3 = u2 * u;
  return {u3 * (10.0 - 15.0 * u + 6.0 * u2), 30.0 * u2 * (1.0 - 2.0 * u + u2),
          60.0 * u * (1.0 - 3.0 * u + 2.0 * u2)};
}

Shape Cycloidal(double u) {
  return {u - std::sin(kTwoPi * u) / kTwoPi, 1.0 - std::cos(kTwoPi * u),
          kTwoPi * std::sin(kTwoPi * u)};
}

// A stroke shape out over [0, T/2] and mirrored back over [T/2, T].
Kinematics Mirrored(Shape (*shape)(double), double stroke, double period, double t) {
  const double half = 0.5 * period;
  const double scale_v = stroke / half;
  const double scale_a = stroke / (half * half);
  if (t <= half) {
    const Shape sh = shape(t / half);
    return {stroke * sh.s, scale_v * sh.ds, scale_a * sh.dds};
  }
  const Shape sh = shape((period - t) / half);
  return {stroke * sh.s, -scale_v * sh.ds, scale_a * sh.dds};
}

}  // namespace

absl::Status ProfileSpec::Validate() const {
  if (shape == ProfileShape::kTrapezoidal &&
      !(std::isfinite(ramp_fraction) && ramp_fraction >= kMinRampFraction &&
        ramp_fraction <= 0.25)) {
    return base::InvalidField("ramp_fraction", ramp_fraction,
                              absl::StrCat("must be in [", kMinRampFraction, ", 0.25]"));
  }
  return absl::OkStatus();
}

Kinematics ProfileAt(const ProfileSpec& spec, double stroke_m, double cycle_hz, double phase) {
  const double period = 1.0 / cycle_hz;
  const double t = phase * period;
  switch (spec.shape) {
    case ProfileShape::kTrapezoidal:
    case ProfileShape::kTriangular:
      return Trapezoid(RampFraction(spec), stroke_m, period, t);
    case ProfileShape::kQuintic:
      return Mirrored(&Quintic, stroke_m, period, t);
    case ProfileShape::kCycloidal:
      return Mirrored(&Cycloidal, stroke_m, period, t);
    case ProfileShape::kSinusoidal: {
      const double w = kTwoPi * cycle_hz;
      return {0.5 * stroke_m * (1.0 - std::cos(w * t)), 0.5 * stroke_m * w * std::sin(w * t),
              0.5 * stroke_m * w * w * std::cos(w * t)};
    }
  }
  return {};
}

double ProfilePeakSpeed(const ProfileSpec& spec, double stroke_m, double cycle_hz) {
  const double period = 1.0 / cycle_hz;
  switch (spec.shape) {
    case ProfileShape::kTrapezoidal:
    case ProfileShape::kTriangular:
      return stroke_m / (period * (0.5 - RampFraction(spec)));
    case ProfileShape::kQuintic:
      return 1.875 * stroke_m / (0.5 * period);  // s'(1/2) = 15/8
    case ProfileShape::kCycloidal:
      return 2.0 * stroke_m / (0.5 * period);  // s'(1/2) = 2
    case ProfileShape::kSinusoidal:
      return kPi * cycle_hz * stroke_m;
  }
  return 0.0;
}

void SampleProfile(const ProfileSpec& spec, double stroke_m, double cycle_hz, int nodes,
                   SampledTrajectory& out) {
  out.Resize(nodes + 1);
  const double period = 1.0 / cycle_hz;
  for (int k = 0; k <= nodes; ++k) {
    const double phase = static_cast<double>(k) / nodes;  // exact at the ramp boundaries
    const Kinematics kin = ProfileAt(spec, stroke_m, cycle_hz, phase);
    out.time_s[k] = phase * period;
    out.position_m[k] = kin.position_m;
    out.velocity_m_s[k] = kin.velocity_m_s;
    out.acceleration_m_s2[k] = kin.acceleration_m_s2;
  }
}

const char* ProfileShapeName(ProfileShape shape) {
  switch (shape) {
    case ProfileShape::kTrapezoidal: return "trapezoidal";
    case ProfileShape::kTriangular: return "triangular";
    case ProfileShape::kQuintic: return "quintic";
    case ProfileShape::kSinusoidal: return "sinusoidal";
    case ProfileShape::kCycloidal: return "cycloidal";
  }
  return "unknown";
}

}  // namespace shuttle::planner
