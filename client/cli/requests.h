// Flags as typed on the command line, and their conversion (units parsed,
// goal chosen) into shuttle.v1 requests. Errors name the flag; values are
// otherwise left to the server's validation.
#pragma once

#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "shuttle/v1/calibrate.pb.h"
#include "shuttle/v1/motion.pb.h"

namespace shuttle::cli {

// The stage a request plans for; every field optional (empty: not set).
struct StageFlags {
  std::string stage;  // --stage: a stage configured on the server
  std::string motor;  // --motor: a catalogue motor
  std::string load;   // --load: mass, e.g. 40lb
  // Overrides of the stage's model (StageModel on the wire), with units:
  std::string lead;            // --lead: ball-screw lead per revolution, e.g. 10mm
  std::string platform_mass;   // --platform-mass, e.g. 4kg
  std::string screw_diameter;  // --screw-diameter, e.g. 16mm
  std::string screw_length;    // --screw-length, e.g. 500mm
  std::string travel;          // --travel: the stage's usable travel, e.g. 300mm
  std::string max_speed;       // --max-speed: the motor's speed cap, e.g. 4000rpm
  std::string rail_friction;   // --rail-friction: coefficient [-]
  std::string encoder_counts;  // --encoder-counts: per revolution [counts/rev]
  // The mechanical values a custom stage otherwise inherits (a Plan lists
  // each it inherits among its assumptions):
  std::string viscous_damping;   // --viscous-damping [N m s/rad]
  std::string screw_efficiency;  // --screw-efficiency: a fraction or %, e.g. 90%
  std::string torque_floor;      // --torque-floor, e.g. 0.1Nm
  std::string coupling_inertia;  // --coupling-inertia [kg m^2]
  std::string rotor_inertia;     // --rotor-inertia [kg m^2]
  std::string screw_density;     // --screw-density [kg/m^3]
};

// PlanOptions; every field optional (empty / 0: the server's default).
struct PlanOptionFlags {
  std::string mode;             // --mode paper|physical
  std::string torque_level;     // --torque-level peak|rated
  bool no_friction = false;     // --no-friction
  int nodes = 0;                // --nodes
  std::string dwell;            // --dwell, e.g. 1ms (bare: ms)
  std::string move_done_delay;  // --move-done-delay (bare: ms)
  std::string ras_delay;          // --ras-delay: the drive's RAS jerk-limit delay (bare: ms)
  std::string move_done_verify;   // --move-done-verify: Move Done verify time (bare: ms)
  std::string in_range_window;    // --in-range-window: Move Done window [counts]
  std::string per_move_overhead;  // --per-move-overhead: replaces the modelled one (bare: ms)
  std::string thermal_time_constant;   // --thermal-time-constant, e.g. 10min (bare: s)
  std::string motor_constant;    // --motor-constant [N m/sqrt(W)]
  std::string regen_efficiency;  // --regen-efficiency [-]
  std::string tracking_limit;    // --tracking-limit: the axis's following-error limit [counts]
};

// What to plan: the goal follows from which of these are set.
struct GoalFlags {
  std::string stroke;         // --stroke
  std::string rate;           // --rate HZ or max
  std::string profile;        // --profile (fixed rate)
  std::string ramp_fraction;  // --ramp-fraction (fixed rate, trapezoidal)
  bool predict = false;       // --predict: the rate of vendor settings
  std::string counts;         // --counts (predict / raw execute)
  std::string vel_limit;      // --vel-limit, e.g. 3000rpm
  std::string acc_limit;      // --acc-limit, e.g. 299880rpm/s
  bool allow_shorter_stroke = false;  // --allow-shorter-stroke (fixed rate)
  std::string duty;                   // --duty continuous|DURATION (max rate)
};

struct PlanFlags {
  StageFlags stage;
  PlanOptionFlags options;
  GoalFlags goal;
  bool omit_trajectory = false;
  std::string axis;  // plan's --axis: plan for that axis (not execute's, which has its own)
};

struct ExecuteFlags {
  PlanFlags plan;               // --stroke/--rate (a plan) or --counts/--vel-limit/... (raw)
  std::string axis;             // --axis
  int cycles = 0;               // --cycles, required
  std::string telemetry_rate;   // --telemetry-rate, e.g. 100hz
  std::string idempotency_key;  // --idempotency-key
  // Stop conditions (ExecuteRequest.stop_if), empty: not checked.
  std::string stop_if_rate_drift;       // --stop-if-rate-drift, e.g. 5%
  int drift_baseline = 0;               // --drift-baseline [cycles], 0: the server's 100
  std::string stop_if_following_error;  // --stop-if-following-error, e.g. 1mm
  std::string stop_if_peak_torque;      // --stop-if-peak-torque, e.g. 3Nm
  std::string max_duration;             // --max-duration, e.g. 72h
  std::string stop_if_rms_over_rated;   // --stop-if-rms-over-rated, e.g. 10min
  // The record policy (ExecuteRequest.record).
  bool keep_all_telemetry = false;  // --keep-all-telemetry
  int full_rate_cycles = 0;         // --full-rate-cycles, 0: the server's 100
  bool detach = false;              // --detach: the server owns the run
};

struct SweepFlags {
  StageFlags stage;
  PlanOptionFlags options;
  std::string strokes;   // --strokes: range start:stop:step or list
  std::string loads;     // --loads: list or range (expanded here)
  std::string motors;    // --motors: comma-separated catalogue names
  std::string profiles;  // --profiles: comma-separated, with --rate
  std::string rate;      // --rate: fixed-rate sweep at this cycle rate
  bool allow_shorter_stroke = false;  // --allow-shorter-stroke, with --rate
  bool execute = false;  // --execute
  int cycles = 0;        // --cycles per executed point
  std::string axis;      // --axis
  bool paper_columns_only = false;  // --paper-columns-only
  bool per_point_events = false;    // --per-point-events
  uint32_t batch_bytes = 0;         // --batch-bytes (0: the server's default)
};

// calibrate: vendor settings that ran and the rate measured with them.
struct CalibrateFlags {
  StageFlags stage;
  PlanOptionFlags options;
  GoalFlags goal;              // --counts, --vel-limit, --acc-limit
  std::string measured_rate;   // --measured-rate, e.g. 2.5hz
  std::string strokes;         // --strokes: re-predict these (list or range)
  std::string axis;            // --axis the settings ran on
  bool save = false;           // --save for the axis
};

// Goal selection for plan:
//   --predict --counts N --vel-limit V --acc-limit A [--dwell D]  -> predict
//   --rate HZ --stroke S                                          -> fixed_rate
//   --stroke S [--rate max]                                       -> max_rate
//   --rate HZ                                                     -> stroke_for_rate
absl::StatusOr<v1::PlanRequest> BuildPlanRequest(const PlanFlags& flags);

// The motion is raw vendor settings (--counts, --vel-limit, --acc-limit,
// --dwell) or a max_rate / stroke_for_rate plan (--stroke, --rate).
absl::StatusOr<v1::ExecuteRequest> BuildExecuteRequest(const ExecuteFlags& flags);

absl::StatusOr<v1::SweepRequest> BuildSweepRequest(const SweepFlags& flags);
absl::StatusOr<v1::CalibrateRequest> BuildCalibrateRequest(const CalibrateFlags& flags);

// `kind`: ramp | abrupt | estop (empty: ramp); --clear excludes --kind.
absl::StatusOr<v1::StopRequest> BuildStopRequest(const std::string& axis, const std::string& kind,
                                                 bool clear);

absl::StatusOr<v1::PlannerMode> ParseMode(absl::string_view text);
absl::StatusOr<v1::TorqueLevel> ParseTorqueLevel(absl::string_view text);
absl::StatusOr<v1::ProfileShape> ParseProfile(absl::string_view text);

}  // namespace shuttle::cli
