// Identification of the drive's inertia and friction from telemetry
// (METHOD.md §5): the method needs accurate I_eff, b and tau_c.
//
// Model fitted, at the motor shaft:
//     T_motor = I_eff alpha + b w + tau_c sign(w)
// by linear least squares over the samples. The speed w and the acceleration
// alpha come from a local quadratic least-squares fit of the velocity over a
// centred window of 2h + 1 samples (a Savitzky-Golay filter on uniform
// samples, with the true sample times otherwise): the fit's value smooths w,
// its slope is alpha, with no phase lag. Samples nearer zero speed than a
// threshold are left out (sign(w) is ill defined there and stick-slip rules),
// as are the h samples at each end. Optionally (outlier_sigma > 0) a trimmed
// fit: samples whose residual exceeds outlier_sigma RMS (where the torque
// switches within the smoothing window, as at every bang-bang reversal) are
// dropped and the fit repeated. On the virtual stage's telemetry trimming
// cuts the residual tenfold but pulls tau_c towards 0, so it is off by
// default. Uncertainty: covariance sigma^2 (A^T A)^-1 with
// sigma^2 = RSS / (n - 3), Student-t 95 % intervals. These assume
// independent residuals and ignore the trimming (so they are optimistic);
// smoothing-induced bias in alpha (which grows with the window and the
// signal's frequency) is not in them either: keep the window well inside
// the shortest acceleration phase.
#pragma once

#include <functional>
#include <vector>

#include "absl/status/statusor.h"

namespace shuttle::planner {

enum class VelocityUnit {
  kRadPerS,     // motor speed [rad/s]
  kMetresPerS,  // platform speed [m/s], converted through the screw lead
};

// Telemetry of one run, one entry per sample, all of the same length.
struct Telemetry {
  std::vector<double> time_s;      // [s] strictly increasing
  std::vector<double> torque_n_m;  // [N m] motor torque at the shaft
  std::vector<double> velocity;    // [rad/s] or [m/s], per IdentificationOptions::velocity_unit
};

struct IdentificationOptions {
  VelocityUnit velocity_unit = VelocityUnit::kRadPerS;
  double lead_m = 0.0;   // [m/rev] in [1e-6, 10]; used (and required) with kMetresPerS
  // [samples] h in [2, 1000]: the smoothing window is 2h + 1 samples. Keep it
  // well inside the shortest acceleration phase: on 1 kHz telemetry of the
  // reference stage, h = 2 recovers I_eff within 2 %, h = 10 overestimates it
  // by 13 % (the window straddles the torque reversals).
  int half_window = 2;
  // [-] in [0, 1): samples with |w| below this fraction of the largest |w|
  // are left out; the threshold is the larger of this and min_speed_rad_s.
  double min_speed_fraction = 0.05;
  double min_speed_rad_s = 0.0;  // [rad/s] >= 0, absolute threshold
  // [-] 0 or in [1, 100]: samples whose residual exceeds this many RMS are
  // dropped and the fit repeated (up to 3 passes); 0 = no trimming.
  double outlier_sigma = 0.0;
  // Asked every few ten thousand samples of the smoothing and between the
  // fit's steps; true ends the fit with CANCELLED. Empty: never.
  std::function<bool()> cancelled;

  // Checks every field; messages name the field and value.
  absl::Status Validate() const;
};

// One fitted parameter with its uncertainty, in the parameter's unit.
struct ParameterEstimate {
  double value = 0.0;
  double std_error = 0.0;  // standard error from the covariance
  double ci95_low = 0.0;   // 95 % confidence interval
  double ci95_high = 0.0;
};

struct IdentificationResult {
  ParameterEstimate inertia;           // [kg m^2] I_eff
  ParameterEstimate viscous;           // [N m s/rad] b
  ParameterEstimate coulomb;           // [N m] tau_c
  double residual_rms_n_m = 0.0;       // [N m] RMS of torque minus fitted torque
  double r_squared = 0.0;              // [-] 1 - RSS / TSS
  int samples_used = 0;                // [-] rows of the regression
  int samples_below_speed = 0;         // [-] left out near zero speed
  int samples_trimmed = 0;             // [-] left out as outliers (outlier_sigma)
  // [-] left out because their smoothing window spans a gap in the samples
  // (a sparse record keeps some cycles, not all: a window across the gap
  // would fit two cycles as one).
  int samples_across_gaps = 0;
  double speed_threshold_rad_s = 0.0;  // [rad/s] the threshold applied
  double condition_number = 0.0;       // [-] of the column-scaled regressor matrix
};

// Fits I_eff, b and tau_c to `telemetry`. Fails on malformed telemetry, too
// few usable samples, or a run that does not excite the three terms apart
// (e.g. constant speed leaves the inertia unidentifiable).
absl::StatusOr<IdentificationResult> IdentifyDrive(const Telemetry& telemetry,
                                                   const IdentificationOptions& options = {});

// Returns the two-sided 95 % quantile of Student's t with `dof` >= 1
// degrees of freedom: tabulated up to 7, a Cornish-Fisher expansion above
// (within 3e-5 of the exact value).
double StudentT975(int dof);

}  // namespace shuttle::planner
