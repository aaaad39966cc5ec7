// The Sweep use case on core types: the grid a request asks for (already
// validated field by field at the wire), each point's columns, and where
// the points go. No proto here.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "shuttle/planner/binding.h"
#include "shuttle/planner/profile.h"
#include "shuttle/planner/servo_planner.h"
#include "shuttle/planner/stage.h"
#include "shuttle/planner/vendor.h"
#include "shuttle/server/plan/plan_types.h"

namespace shuttle::server {

// Bounds on a sweep, so no request asks for unbounded work.
inline constexpr int kMaxSweepAxisValues = 100000;   // per list or range
inline constexpr int64_t kMaxSweepPoints = 1000000;  // in the whole grid
inline constexpr size_t kMaxNameBytes = 256;         // a motor, stage or axis name

// A grid cell's stage: the request's stage with the cell's motor (empty:
// the stage's own) and load [kg] (unset: the stage's own), resolved over
// `axis_stage` when the points run on an axis, else over the server's
// default stage. The wire layer makes it: the stage is described in the
// request's terms (catalogue names, overrides).
using CellStage = std::function<absl::StatusOr<planner::StageModel>(
    const std::string& motor, std::optional<double> load_kg,
    const planner::StageModel* axis_stage)>;

// An executed point's run record: the ExecuteRequest it amounts to (the
// cell's stage, a predict goal of `settings`, `cycles`), as JSON.
using PointRecord = std::function<std::string(const std::string& axis, const std::string& motor,
                                              std::optional<double> load_kg,
                                              const planner::VendorSettings& settings,
                                              int cycles)>;

struct SweepCall {
  std::vector<double> strokes_m;            // [m] each point's, innermost
  size_t listed_strokes = 0;                // of strokes_m, from strokes_m (the rest: stroke_range)
  std::vector<std::string> motors;          // catalogue names; "" = the stage's motor
  std::vector<double> loads_kg;             // [kg]; empty: the stage's load
  std::optional<double> stage_load_kg;      // [kg] the request's stage's own, if it says
  std::vector<planner::ProfileShape> profiles;  // fixed-rate sweeps; one otherwise
  // The request listed its profiles: they shape each point's settings, as
  // a Plan's profile does (FixedRateGoal::profile_given).
  bool profiles_given = false;
  double cycle_hz = 0.0;                    // [Hz] 0: max-rate points
  // Fixed-rate points keep the rate on a shorter stroke rather than be
  // refused as Plan refuses them.
  bool allow_shorter_stroke = false;
  int cycles_per_point = 3;                 // executed points
  bool execute = false;
  std::string axis;                         // executed points run here
  bool paper_columns_only = false;
  planner::ServoOptions servo;              // validated
  ReportRequest reports;                    // validated with no motor; completed per cell
  CellStage stage;
  PointRecord record;

  bool fixed_rate() const { return cycle_hz > 0.0; }
  uint64_t total_points() const {
    return static_cast<uint64_t>(motors.size()) * (loads_kg.empty() ? 1 : loads_kg.size()) *
           profiles.size() * strokes_m.size();
  }
};

// One point's columns (plan.proto and sweep.proto say what each means).
struct SweepPoint {
  uint64_t index = 0;
  std::string motor;
  double load_kg = 0.0;                  // [kg]
  std::string profile;
  double stroke_m = 0.0;                 // [m] requested (max rate) or achieved (fixed rate)
  double requested_stroke_m = 0.0;       // [m] fixed rate: asked for
  double stroke_shortfall_m = 0.0;       // [m] fixed rate, allow_shorter_stroke: short of it
  double cycle_hz = 0.0;                 // [Hz] planned
  double predicted_cycle_hz = 0.0;       // [Hz]
  double predicted_cycle_hz_low = 0.0;   // [Hz]
  double predicted_cycle_hz_high = 0.0;  // [Hz]
  double per_move_overhead_ms = 0.0;     // [ms]
  double measured_cycle_hz = 0.0;        // [Hz] executed points only
  bool executed = false;
  std::string run_id;
  std::optional<planner::VendorSettings> vendor_settings;
  std::optional<planner::BindingConstraint> binding;  // set once the point is planned
  std::string error;                     // a point that failed: why (status's message)
  // A point that failed: its status, fields in the Sweep request's terms
  // (strokes_m[k], cycle_hz, loads_kg[j], motors[m]).
  absl::Status status;
  double time_optimal_cycle_hz = 0.0;    // [Hz]
  double symmetric_cycle_hz = 0.0;       // [Hz]
  double paper_method_cycle_hz = 0.0;    // [Hz]
  double feasible_cycle_hz = 0.0;        // [Hz]
  std::optional<planner::VendorSettings> feasible_settings;
  double periodic_stroke_m = 0.0;        // [m]
  double rms_torque_n_m = 0.0;           // [N m]
  double rated_torque_n_m = 0.0;         // [N m]
  bool thermal_continuous = false;
  double thermal_time_allowed_s = 0.0;   // [s] from cold; 0 when continuous
  double energy_per_cycle_j = 0.0;       // [J] net electrical
  double regenerated_share = 0.0;        // [-]
};

// Where a sweep's points go, in index order. Each call is false once the
// stream is broken or cancelled.
class SweepSink {
 public:
  virtual ~SweepSink() = default;
  virtual bool Add(SweepPoint&& point) = 0;
  // Between chunks of points: sends what waits if its time has come.
  virtual bool FlushIfDue() = 0;
  virtual bool Flush() = 0;
};

}  // namespace shuttle::server
