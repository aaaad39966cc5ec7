// The Identify use case on core types: a recorded run to fit, and what the
// fit finds and predicts with it. No proto here.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "shuttle/planner/identification.h"
#include "shuttle/planner/stage.h"
#include "shuttle/server/plan/execution_policy.h"

namespace shuttle::server {

// What a recorded run ran, read back from its request (the record keeps
// the ExecuteRequest in its wire form: the service reads it).
using RecordedMotion = std::function<absl::StatusOr<MotionSpec>(const std::string& request_json)>;

struct IdentifyCall {
  std::string run_id;                       // not empty
  planner::IdentificationOptions options;   // validated; the lead is the run's axis's
  RecordedMotion motion_of;
};

struct IdentifyResult {
  std::string run_id;
  std::string axis;
  planner::ParameterEstimate inertia;       // [kg m^2] I_eff
  planner::ParameterEstimate viscous;       // [N m s/rad]
  planner::ParameterEstimate coulomb;       // [N m]
  double residual_rms_n_m = 0.0;            // [N m]
  double r_squared = 0.0;                   // [-]
  int samples_used = 0;
  int samples_below_speed = 0;
  int samples_trimmed = 0;
  double speed_threshold_rad_s = 0.0;       // [rad/s]
  double condition_number = 0.0;            // [-]
  double model_effective_inertia_kg_m2 = 0.0;
  double model_viscous_damping_n_m_s_per_rad = 0.0;
  double model_coulomb_torque_n_m = 0.0;    // [N m]
  planner::StageModel identified_stage;
  double measured_cycle_hz = 0.0;           // [Hz]
  double model_predicted_cycle_hz = 0.0;    // [Hz] 0: not predicted
  double model_rate_error = 0.0;            // [-]
  double modelled_per_move_overhead_ms = 0.0;             // [ms]
  std::optional<double> identified_per_move_overhead_ms;  // [ms]
  double identified_predicted_cycle_hz = 0.0;             // [Hz]
  double identified_rate_error = 0.0;                     // [-]
  std::vector<std::string> warnings;
};

}  // namespace shuttle::server
