// The full planner (METHOD.md §3): "keep the time, cap the torque".
//
// Given a desired profile, stroke and cycle rate, it computes the desired
// torque, the max trajectory at that rate and, at the decision point, either
// caps the desired torque on the envelope and integrates it (real torque) or
// falls back to the max trajectory (max to real).
#pragma once

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "shuttle/planner/binding.h"
#include "shuttle/planner/planner_options.h"
#include "shuttle/planner/profile.h"
#include "shuttle/planner/stage.h"
#include "shuttle/planner/trajectory.h"

namespace shuttle::planner {

struct FixedRateRequest {
  ProfileSpec profile;
  double stroke_m = 0.04;  // [m] desired one-way stroke
  double cycle_hz = 2.0;   // [Hz] cycle rate, kept
  PlannerOptions options;

  absl::Status Validate(const StageModel& stage) const;
  // The C++ that rebuilds this request, to paste into a test (request_code.h).
  std::string ToString() const;
};

enum class Branch {
  kRealTorque,  // desired torque capped on the envelope, then integrated
  kMaxToReal,   // desired peak speed beyond the max trajectory's: the max trajectory
};

struct FixedRatePlan {
  Branch branch = Branch::kRealTorque;
  std::string branch_reason;       // why, with the two peak speeds
  double desired_peak_rpm = 0.0;   // [rpm]
  double max_trajectory_peak_rpm = 0.0;  // [rpm]
  double max_trajectory_stroke_m = 0.0;  // [m] D_max at this rate
  SampledTrajectory desired;       // the profile, with its net and motor torques
  SampledTrajectory real;          // the result
  double achieved_stroke_m = 0.0;  // [m] the farthest position of the result
  double end_position_drift_m = 0.0;     // [m] position at T minus position at 0
  double end_velocity_drift_m_s = 0.0;   // [m/s] velocity at T (should be 0)
  double peak_rpm = 0.0;                 // [rpm] of the result
  double peak_motor_torque_n_m = 0.0;    // [N m] of the result
  double rms_motor_torque_n_m = 0.0;     // [N m] of the result over the cycle
  int capped_nodes = 0;                  // nodes where the envelope capped the torque
  bool leans_on_torque_floor = false;    // the floor, not the curve, bound somewhere
  BindingConstraint binding;
  std::vector<std::string> warnings;
};

// Plans a fixed-rate cycle. Paper mode reproduces the published method;
// physical mode integrates exactly and bounds braking by the braking envelope.
absl::StatusOr<FixedRatePlan> PlanFixedRate(const StageModel& stage,
                                            const FixedRateRequest& request);

// The same on an envelope already built for `stage` with
// `request.options.envelope` (one envelope per Plan, shared by its
// reports). Preconditions: `stage` is valid; the request is checked here.
absl::StatusOr<FixedRatePlan> PlanFixedRate(const StageModel& stage, const TorqueEnvelope& env,
                                            const FixedRateRequest& request);

const char* BranchName(Branch branch);

}  // namespace shuttle::planner
