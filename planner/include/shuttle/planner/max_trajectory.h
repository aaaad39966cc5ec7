// The max trajectory at a cycle rate (METHOD.md §3 step 1): accelerate from
// rest on the drive envelope for a quarter period (capped at the motor's
// speed limit), then mirror. Its stroke D_max(f) is the longest the motor can
// drive at that rate with a symmetric profile.
#pragma once

#include "shuttle/planner/closed_form.h"
#include "shuttle/planner/envelope.h"
#include "shuttle/planner/planner_options.h"
#include "shuttle/planner/trajectory.h"

namespace shuttle::planner {

// The accelerating quarter of the max trajectory.
struct QuarterResult {
  double angle_rad = 0.0;         // [rad] motor angle at T/4 (half the stroke)
  double peak_speed_rad_s = 0.0;  // [rad/s] speed at T/4
  bool reaches_speed_cap = false; // the motor's speed limit bound the motion
  bool leans_on_floor = false;    // some of it ran where the torque floor set the torque
};

// The paper scheme's state at each step j = 0..steps of the quarter.
struct PaperSteps {
  Eigen::ArrayXd angle_rad;     // [rad]
  Eigen::ArrayXd speed_rad_s;   // [rad/s]
  Eigen::ArrayXd accel_rad_s2;  // [rad/s^2] the acceleration used from step j
};

// Steps the paper's scheme: `steps` steps of dt over the quarter period:
// a = alpha_max(w), w' = min(w + a dt, cap), theta' = theta + w dt + (w' - w) dt / 2.
// Records every step in `trace` when it is given.
QuarterResult PaperQuarter(const TorqueEnvelope& envelope, double quarter_period_s, int steps,
                           PaperSteps* trace = nullptr);

// PaperQuarter's result (the same bits) and d angle / d quarter_period_s
// [rad/s] of the stepped scheme, carried through its steps exactly: what a
// Newton solve of the paper's max rate needs.
struct PaperQuarterSlope {
  QuarterResult quarter;
  double angle_per_quarter_period = 0.0;  // [rad/s]
};
PaperQuarterSlope PaperQuarterWithSlope(const TorqueEnvelope& envelope, double quarter_period_s,
                                        int steps);

// The exact quarter from the closed form.
QuarterResult ExactQuarter(const TorqueEnvelope& envelope, const AccelerationProfile& profile,
                           double quarter_period_s);

// Fills `out` with the full max-trajectory cycle at `cycle_hz` sampled at
// options.nodes + 1 nodes (paper stepping or closed form by mode), and
// returns its quarter summary.
QuarterResult SampleMaxTrajectory(const TorqueEnvelope& envelope, double metres_per_rad,
                                  double cycle_hz, const PlannerOptions& options,
                                  SampledTrajectory& out);

}  // namespace shuttle::planner
