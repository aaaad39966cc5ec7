// The Plan use case on core types: its request (a goal on a resolved stage
// with prepared options) and its result (what a PlanResponse carries,
// before the wire layer puts it there: wire/plan_wire.h). No proto here.
#pragma once

#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "absl/status/statusor.h"
#include "shuttle/planner/binding.h"
#include "shuttle/planner/energy.h"
#include "shuttle/planner/envelope.h"
#include "shuttle/planner/feasible_settings.h"
#include "shuttle/planner/full_planner.h"
#include "shuttle/planner/periodic_plan.h"
#include "shuttle/planner/profile.h"
#include "shuttle/planner/servo_planner.h"
#include "shuttle/planner/thermal.h"
#include "shuttle/planner/time_optimal.h"
#include "shuttle/planner/trajectory.h"
#include "shuttle/planner/vendor.h"
#include "shuttle/planner/vendor_cycle.h"

namespace shuttle::server {

// --- the request ---

// How long a max-rate motion must run: the thermal model decides the rate.
struct Duty {
  bool continuous = false;  // indefinitely: RMS torque within the rated curve
  double duration_s = 0.0;  // [s] > 0: a run of this length from cold
};

struct MaxRateGoal {
  double stroke_m = 0.0;       // [m]
  std::optional<Duty> duty;    // unset: the max rate
};
struct StrokeForRateGoal {
  double cycle_hz = 0.0;  // [Hz]
};
struct PredictGoal {
  planner::VendorSettings settings;  // the options' drive timing fills what they leave unset
};
struct FixedRateGoal {
  planner::ProfileShape shape = planner::ProfileShape::kTrapezoidal;
  double ramp_fraction = 0.0;  // [-] 0: the profile's default
  double stroke_m = 0.0;       // [m]
  double cycle_hz = 0.0;       // [Hz]
  bool allow_shorter_stroke = false;
  // The request asked for the profile (its shape or ramp): it then shapes
  // the settings (a stroke it cannot keep is refused, or shortened). Else
  // the settings are the servo's own move, and the profile's trajectory is
  // only reported beside them.
  bool profile_given = false;
};
using PlanGoal =
    std::variant<std::monostate, FixedRateGoal, MaxRateGoal, StrokeForRateGoal, PredictGoal>;

// The models of the thermal and energy reports, and the tracking limit a
// recommendation keeps clear of.
struct ReportOptions {
  planner::ThermalOptions thermal;
  planner::EnergyOptions energy;
  // [counts] The axis's following-error limit the recommendation keeps its
  // lag within (recommendation.h), > 0.
  double tracking_limit_counts = planner::kDefaultTrackingLimitCounts;
  bool tracking_limit_from_request = false;  // else an axis may set its own
  // Where tracking_limit_counts came from: "request", "axis 'NAME'", or
  // empty for the planner's default (then a Plan lists it as assumed).
  std::string tracking_limit_source;
  // Where the thermal time constant and the motor constant came from:
  // "request", "motor catalogue (<motor>)", or a placeholder said as such.
  std::string thermal_source;
  std::string energy_source;
  bool thermal_placeholder = false;  // the time constant is the planner's placeholder
};

// The report models as a request gives them (ReportOptionsFor completes them).
struct ReportRequest {
  std::optional<double> thermal_time_constant_s;        // [s]
  std::optional<double> motor_constant_n_m_per_sqrt_w;  // [N m/sqrt(W)]
  std::optional<double> regen_efficiency;               // [-]
  std::optional<double> tracking_limit_counts;          // [counts]
};

// [counts] The largest tracking limit a request may give.
inline constexpr double kMaxTrackingLimitCounts = 1e9;

// How much a plan reports beside its result.
enum class PlanDetail {
  kFull,       // with the plan's reports (plan_reports.h) and the recommendation
  kReports,    // the reports without the recommendation: plan-only sweeps' columns
  kAnswer,     // the result and its recommendation (recommendation.h): what Execute runs
  kPaperOnly,  // the result alone (a fixed rate without its settings): fast sweeps
};

// A Plan's options as its request gives them, validated.
struct PlanOptions {
  planner::ServoOptions servo;
  ReportOptions reports;
};

// What a Plan needs beside its goal, made once: the options and the torque
// envelope that the plan and every report share. A sweep makes one per
// grid cell (stage and options), not per point.
struct PreparedPlan {
  planner::ServoOptions options;
  ReportOptions reports;
  // The envelope of the options on the stage, or why there is none (the
  // goal reports it, as the planner would have).
  absl::StatusOr<planner::TorqueEnvelope> envelope = absl::UnknownError("not prepared");
};

struct PlanCall {
  PlanGoal goal;
  PlanDetail detail = PlanDetail::kFull;
  bool omit_trajectory = false;  // leave the sampled trajectories out
};

// --- the result ---

enum class PlanBranch { kMaxTrajectory, kRealTorque, kMaxToReal, kVendorPrediction, kDuty };
enum class RecommendationKind { kMaxRate, kTracking, kTargetRate, kDuty, kPredict };

// Settings and their prediction, with where their drive timing came from.
struct PredictedSettings {
  planner::VendorSettings settings;
  planner::VendorPrediction prediction;
  std::string timing_source;  // "request", "request (per_move_overhead_ms)", "defaults"
};

// A value a Plan rests on that neither the request nor the stage it named
// gave (issue 25, item 4): a placeholder, a default, an estimate.
struct Assumption {
  std::string name;    // the field it stands for, e.g. "stage.viscous_damping_n_m_s_per_rad"
  double value = 0.0;  // in `unit`
  std::string unit;
  std::string source;  // where the value came from, and what to set to replace it
};

// The one answer a Plan leads with: what to program.
struct Recommendation {
  planner::VendorSettings settings;     // rounded as the drive takes them
  planner::VendorPrediction prediction;
  double stroke_m = 0.0;                // [m] as the counts give it
  bool followable = false;              // the motor follows the command at every speed
  RecommendationKind kind = RecommendationKind::kMaxRate;
  planner::BindingConstraint binding;
  std::string why;                      // one sentence
  std::string thermal_time_constant_source;
  bool thermal_continuous = false;
  double thermal_time_allowed_s = 0.0;  // [s] from cold; 0 when continuous
  double stroke_shortfall_m = 0.0;      // [m] allow_shorter_stroke: requested minus these
};

// The reports beside a result (METHOD.md section 5); each one that cannot
// be made is unset and said in the result's warnings.
struct PlanReports {
  std::optional<planner::TimeOptimalPlan> time_optimal;
  std::optional<planner::FeasibleSettings> feasible;
  std::optional<planner::Followability> followability;
  std::optional<planner::PeriodicPlan> periodic;
  bool periodic_trajectory = false;  // the periodic plan's trajectory goes out too
  std::optional<planner::ThermalCheck> thermal;
  std::string thermal_source;
  std::optional<planner::CycleEnergy> energy;
  std::string energy_source;
};

// A fixed-rate plan's own figures.
struct FixedRateFigures {
  double desired_peak_rpm = 0.0;         // [rpm]
  double max_trajectory_peak_rpm = 0.0;  // [rpm]
  double max_trajectory_stroke_m = 0.0;  // [m]
  double end_position_drift_m = 0.0;     // [m] after one cycle
  double end_velocity_drift_m_s = 0.0;   // [m/s] after one cycle
  double peak_motor_torque_n_m = 0.0;    // [N m]
  double rms_motor_torque_n_m = 0.0;     // [N m]
  int capped_nodes = 0;
};

struct PlanResult {
  PlanBranch branch = PlanBranch::kMaxTrajectory;
  std::string branch_reason;
  // What stroke_m, cycle_hz, peak_rpm, binding and the trajectory describe
  // (the recommendation is what is programmed).
  std::string trajectory_name;
  std::vector<Assumption> assumptions;  // in the order they matter most
  planner::PlannerMode mode = planner::PlannerMode::kPaper;
  double effective_inertia_kg_m2 = 0.0;  // [kg m^2]
  double stroke_m = 0.0;                 // [m] achieved (fixed rate) or planned
  double cycle_hz = 0.0;                 // [Hz] planned
  double peak_rpm = 0.0;                 // [rpm]
  // The goal's own settings and their prediction (unset: a fixed rate
  // planned without settings, PlanDetail::kPaperOnly).
  std::optional<PredictedSettings> settings;
  planner::BindingConstraint binding;
  std::vector<std::string> warnings;
  bool reaches_speed_cap = false;
  bool leans_on_torque_floor = false;
  std::optional<FixedRateFigures> fixed_rate;
  std::optional<planner::SampledTrajectory> trajectory;  // the result's cycle
  std::optional<planner::SampledTrajectory> desired;     // fixed rate: the profile's
  PlanReports reports;
  std::optional<Recommendation> recommendation;
  double stroke_shortfall_m = 0.0;  // [m] fixed rate with allow_shorter_stroke
};

}  // namespace shuttle::server
