// Desired back-and-forth trajectories (METHOD.md §2), in closed form.
//
// One cycle of period T = 1/f: position starts at 0, reaches the stroke D at
// T/2 and returns to 0 at T, with zero velocity at both ends.
#pragma once

#include <string>

#include "absl/status/status.h"
#include "shuttle/planner/trajectory.h"

namespace shuttle::planner {

enum class ProfileShape {
  kTrapezoidal,  // ramps of `ramp_fraction` of T, constant velocity between
  kTriangular,   // the trapezoid with no constant-velocity part (ramp fraction 0.25)
  kQuintic,      // minimum-jerk 10u^3 - 15u^4 + 6u^5 on each half period
  kSinusoidal,   // x = D (1 - cos 2 pi f t) / 2, what a crank gives
  kCycloidal,    // x = D (u - sin(2 pi u) / (2 pi)) on each half period
};

// [-] The shortest trapezoid ramp, as a fraction of the period: shorter
// ones ask accelerations no drive has (a subnormal one, infinite ones).
inline constexpr double kMinRampFraction = 1e-3;

struct ProfileSpec {
  ProfileShape shape = ProfileShape::kTrapezoidal;
  // [-] trapezoidal only: duration of the ramp from rest to full speed, as a
  // fraction of the period, in [kMinRampFraction, 0.25]. The paper's split is 0.125.
  double ramp_fraction = 0.125;

  absl::Status Validate() const;
};

// Position [m], velocity [m/s] and acceleration [m/s^2] at one instant.
struct Kinematics {
  double position_m = 0.0;
  double velocity_m_s = 0.0;
  double acceleration_m_s2 = 0.0;
};

// Returns the desired kinematics at `phase` in [0, 1] of a cycle of the
// given stroke [m] and cycle rate [Hz].
Kinematics ProfileAt(const ProfileSpec& spec, double stroke_m, double cycle_hz, double phase);

// Returns the peak speed [m/s] of the profile.
double ProfilePeakSpeed(const ProfileSpec& spec, double stroke_m, double cycle_hz);

// Fills time, position, velocity and acceleration of `out` with `nodes` + 1
// samples at t_k = k T / nodes, k = 0..nodes (the last closes the cycle).
// Torque and rpm columns are left to the caller.
void SampleProfile(const ProfileSpec& spec, double stroke_m, double cycle_hz, int nodes,
                   SampledTrajectory& out);

const char* ProfileShapeName(ProfileShape shape);

}  // namespace shuttle::planner
