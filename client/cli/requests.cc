// Flags to shuttle.v1 requests.
#include "cli/requests.h"

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/ascii.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "absl/strings/strip.h"
#include "cli/units.h"
#include "shuttle/base/vendor_defaults.h"

namespace shuttle::cli {
namespace {

absl::Status FlagError(absl::string_view flag, absl::string_view message) {
  return absl::InvalidArgumentError(absl::StrCat(flag, ": ", message));
}

// Parses a quantity flag, prefixing an error with the flag's name.
absl::StatusOr<double> FlagQuantity(absl::string_view flag, const std::string& text,
                                    Quantity quantity) {
  absl::StatusOr<double> value = ParseQuantity(text, quantity);
  if (!value.ok()) return FlagError(flag, value.status().message());
  return value;
}

std::string Lower(absl::string_view text) {
  return absl::AsciiStrToLower(absl::StripAsciiWhitespace(text));
}

// A number without a unit (the flag's unit is fixed).
absl::StatusOr<double> PlainNumber(absl::string_view flag, const std::string& text) {
  double value = 0.0;
  if (!absl::SimpleAtod(text, &value) || !std::isfinite(value)) {
    return FlagError(flag, absl::StrCat("'", text, "' is not a finite number"));
  }
  return value;
}

absl::Status ApplyStage(const StageFlags& flags, v1::StageModel* stage) {
  stage->set_stage_name(flags.stage);
  if (!flags.motor.empty()) stage->mutable_motor()->set_catalog_name(flags.motor);
  if (!flags.load.empty()) {
    absl::StatusOr<double> load = FlagQuantity("--load", flags.load, Quantity::kMass);
    if (!load.ok()) return load.status();
    stage->set_load_kg(*load);
  }
  struct Override {
    const char* flag;
    const std::string& text;
    std::optional<Quantity> quantity;  // none: a plain number (a coefficient, counts)
    void (*set)(v1::StageModel*, double);
  };
  const Override overrides[] = {
      {"--lead", flags.lead, Quantity::kLength,
       [](v1::StageModel* s, double v) { s->mutable_screw()->set_lead_m(v); }},
      {"--platform-mass", flags.platform_mass, Quantity::kMass,
       [](v1::StageModel* s, double v) { s->set_platform_mass_kg(v); }},
      {"--screw-diameter", flags.screw_diameter, Quantity::kLength,
       [](v1::StageModel* s, double v) { s->mutable_screw()->set_diameter_m(v); }},
      {"--screw-length", flags.screw_length, Quantity::kLength,
       [](v1::StageModel* s, double v) { s->mutable_screw()->set_length_m(v); }},
      {"--travel", flags.travel, Quantity::kLength,
       [](v1::StageModel* s, double v) { s->set_travel_m(v); }},
      {"--max-speed", flags.max_speed, Quantity::kSpeed,
       [](v1::StageModel* s, double v) { s->mutable_motor()->set_max_speed_rpm(v); }},
      {"--rail-friction", flags.rail_friction, std::nullopt,
       [](v1::StageModel* s, double v) { s->set_rail_friction_coefficient(v); }},
      {"--encoder-counts", flags.encoder_counts, std::nullopt,
       [](v1::StageModel* s, double v) { s->mutable_motor()->set_encoder_counts_per_rev(v); }},
      {"--viscous-damping", flags.viscous_damping, std::nullopt,
       [](v1::StageModel* s, double v) { s->set_viscous_damping_n_m_s_per_rad(v); }},
      {"--screw-efficiency", flags.screw_efficiency, Quantity::kFraction,
       [](v1::StageModel* s, double v) { s->mutable_screw()->set_efficiency(v); }},
      {"--torque-floor", flags.torque_floor, Quantity::kTorque,
       [](v1::StageModel* s, double v) { s->set_torque_floor_n_m(v); }},
      {"--coupling-inertia", flags.coupling_inertia, std::nullopt,
       [](v1::StageModel* s, double v) { s->set_coupling_inertia_kg_m2(v); }},
      {"--rotor-inertia", flags.rotor_inertia, std::nullopt,
       [](v1::StageModel* s, double v) { s->mutable_motor()->set_rotor_inertia_kg_m2(v); }},
      {"--screw-density", flags.screw_density, std::nullopt,
       [](v1::StageModel* s, double v) { s->mutable_screw()->set_density_kg_m3(v); }},
  };
  for (const Override& o : overrides) {
    if (o.text.empty()) continue;
    absl::StatusOr<double> value =
        o.quantity ? FlagQuantity(o.flag, o.text, *o.quantity) : PlainNumber(o.flag, o.text);
    if (!value.ok()) return value.status();
    o.set(stage, *value);
  }
  return absl::OkStatus();
}

absl::Status ApplyOptions(const PlanOptionFlags& flags, v1::PlanOptions* options) {
  if (!flags.mode.empty()) {
    absl::StatusOr<v1::PlannerMode> mode = ParseMode(flags.mode);
    if (!mode.ok()) return mode.status();
    options->set_mode(*mode);
  }
  if (!flags.torque_level.empty()) {
    absl::StatusOr<v1::TorqueLevel> level = ParseTorqueLevel(flags.torque_level);
    if (!level.ok()) return level.status();
    options->set_torque_level(*level);
  }
  if (flags.no_friction) options->set_friction(false);
  options->set_nodes(flags.nodes);
  if (!flags.dwell.empty()) {
    absl::StatusOr<double> dwell = FlagQuantity("--dwell", flags.dwell, Quantity::kTimeMs);
    if (!dwell.ok()) return dwell.status();
    options->set_dwell_ms(*dwell);
  }
  if (!flags.move_done_delay.empty()) {
    absl::StatusOr<double> delay =
        FlagQuantity("--move-done-delay", flags.move_done_delay, Quantity::kTimeMs);
    if (!delay.ok()) return delay.status();
    options->set_move_done_delay_ms(*delay);
  }
  // The drive's timing (the server checks the ranges and names the field).
  const struct {
    const char* flag;
    const std::string& text;
    void (v1::PlanOptions::*set)(double);
  } timing[] = {
      {"--ras-delay", flags.ras_delay, &v1::PlanOptions::set_ras_delay_ms},
      {"--move-done-verify", flags.move_done_verify, &v1::PlanOptions::set_move_done_verify_ms},
      {"--per-move-overhead", flags.per_move_overhead, &v1::PlanOptions::set_per_move_overhead_ms},
  };
  for (const auto& t : timing) {
    if (t.text.empty()) continue;
    absl::StatusOr<double> ms = FlagQuantity(t.flag, t.text, Quantity::kTimeMs);
    if (!ms.ok()) return ms.status();
    (options->*t.set)(*ms);
  }
  if (!flags.in_range_window.empty()) {
    absl::StatusOr<double> window = PlainNumber("--in-range-window", flags.in_range_window);
    if (!window.ok()) return window.status();
    options->set_in_range_window_counts(*window);
  }
  if (!flags.thermal_time_constant.empty()) {
    absl::StatusOr<double> tau = FlagQuantity("--thermal-time-constant",
                                              flags.thermal_time_constant, Quantity::kDurationS);
    if (!tau.ok()) return tau.status();
    options->set_thermal_time_constant_s(*tau);
  }
  // The server checks the ranges and names the field.
  if (!flags.motor_constant.empty()) {
    absl::StatusOr<double> k = PlainNumber("--motor-constant", flags.motor_constant);
    if (!k.ok()) return k.status();
    options->set_motor_constant_n_m_per_sqrt_w(*k);
  }
  if (!flags.regen_efficiency.empty()) {
    absl::StatusOr<double> eta = PlainNumber("--regen-efficiency", flags.regen_efficiency);
    if (!eta.ok()) return eta.status();
    options->set_regen_efficiency(*eta);
  }
  if (!flags.tracking_limit.empty()) {
    absl::StatusOr<double> counts = PlainNumber("--tracking-limit", flags.tracking_limit);
    if (!counts.ok()) return counts.status();
    options->set_tracking_limit_counts(*counts);
  }
  return absl::OkStatus();
}

bool AnyVendorFlag(const GoalFlags& goal) {
  return !goal.counts.empty() || !goal.vel_limit.empty() || !goal.acc_limit.empty();
}

// Builds vendor settings from --counts, --vel-limit, --acc-limit (all three
// required) and the dwell and move-done delay of `options`.
absl::StatusOr<v1::VendorSettings> BuildVendorSettings(const GoalFlags& goal,
                                                       const v1::PlanOptions& options) {
  if (goal.counts.empty() || goal.vel_limit.empty() || goal.acc_limit.empty()) {
    return absl::InvalidArgumentError(
        "vendor settings need all of --counts, --vel-limit and --acc-limit");
  }
  v1::VendorSettings vendor;
  int64_t counts = 0;
  if (!absl::SimpleAtoi(absl::StripAsciiWhitespace(goal.counts), &counts)) {
    return FlagError("--counts", absl::StrCat("'", goal.counts, "': expected an integer"));
  }
  vendor.set_distance_counts(counts);
  absl::StatusOr<double> vel = FlagQuantity("--vel-limit", goal.vel_limit, Quantity::kSpeed);
  if (!vel.ok()) return vel.status();
  vendor.set_vel_limit_rpm(*vel);
  absl::StatusOr<double> acc = FlagQuantity("--acc-limit", goal.acc_limit, Quantity::kAcceleration);
  if (!acc.ok()) return acc.status();
  vendor.set_acc_limit_rpm_s(*acc);
  // The vendor move's defaults when --dwell or --move-done-delay is not given.
  vendor.set_dwell_ms(options.has_dwell_ms() ? options.dwell_ms() : base::kDefaultDwellMs);
  vendor.set_move_done_delay_ms(options.has_move_done_delay_ms() ? options.move_done_delay_ms()
                                                                 : base::kDefaultMoveDoneDelayMs);
  if (options.has_ras_delay_ms()) vendor.set_ras_delay_ms(options.ras_delay_ms());
  if (options.has_move_done_verify_ms()) vendor.set_move_done_verify_ms(options.move_done_verify_ms());
  if (options.has_in_range_window_counts()) {
    vendor.set_in_range_window_counts(options.in_range_window_counts());
  }
  if (options.has_per_move_overhead_ms()) {
    vendor.set_per_move_overhead_ms(options.per_move_overhead_ms());
  }
  return vendor;
}

}  // namespace

absl::StatusOr<v1::PlannerMode> ParseMode(absl::string_view text) {
  const std::string mode = Lower(text);
  if (mode == "paper") return v1::PLANNER_MODE_PAPER;
  if (mode == "physical") return v1::PLANNER_MODE_PHYSICAL;
  return FlagError("--mode", absl::StrCat("'", text, "': expected paper or physical"));
}

absl::StatusOr<v1::TorqueLevel> ParseTorqueLevel(absl::string_view text) {
  const std::string level = Lower(text);
  if (level == "peak") return v1::TORQUE_LEVEL_PEAK;
  if (level == "rated") return v1::TORQUE_LEVEL_RATED;
  return FlagError("--torque-level", absl::StrCat("'", text, "': expected peak or rated"));
}

absl::StatusOr<v1::ProfileShape> ParseProfile(absl::string_view text) {
  const std::string profile = Lower(text);
  if (profile == "trapezoidal") return v1::PROFILE_SHAPE_TRAPEZOIDAL;
  if (profile == "triangular") return v1::PROFILE_SHAPE_TRIANGULAR;
  if (profile == "quintic") return v1::PROFILE_SHAPE_QUINTIC;
  if (profile == "sinusoidal") return v1::PROFILE_SHAPE_SINUSOIDAL;
  if (profile == "cycloidal") return v1::PROFILE_SHAPE_CYCLOIDAL;
  return FlagError("--profile", absl::StrCat("'", text,
                                             "': expected trapezoidal, triangular, quintic, "
                                             "sinusoidal or cycloidal"));
}

absl::StatusOr<v1::PlanRequest> BuildPlanRequest(const PlanFlags& flags) {
  v1::PlanRequest request;
  if (absl::Status s = ApplyStage(flags.stage, request.mutable_stage()); !s.ok()) return s;
  if (absl::Status s = ApplyOptions(flags.options, request.mutable_options()); !s.ok()) return s;
  request.set_omit_trajectory(flags.omit_trajectory);
  request.set_axis(flags.axis);
  const GoalFlags& goal = flags.goal;

  if (goal.predict) {
    if (!goal.stroke.empty() || !goal.rate.empty() || !goal.profile.empty()) {
      return absl::InvalidArgumentError(
          "--predict takes --counts, --vel-limit, --acc-limit and --dwell, not --stroke, "
          "--rate or --profile");
    }
    absl::StatusOr<v1::VendorSettings> vendor = BuildVendorSettings(goal, request.options());
    if (!vendor.ok()) return vendor.status();
    *request.mutable_predict()->mutable_vendor_settings() = *vendor;
    return request;
  }
  if (AnyVendorFlag(goal)) {
    return absl::InvalidArgumentError(
        "--counts, --vel-limit and --acc-limit predict a rate: add --predict");
  }
  if (goal.stroke.empty() && goal.rate.empty()) {
    return absl::InvalidArgumentError(
        "say what to plan: --stroke (max rate), --rate (stroke for a rate), both (fixed rate) "
        "or --predict with vendor settings");
  }
  RateSpec rate{true, 0.0};
  if (!goal.rate.empty()) {
    absl::StatusOr<RateSpec> parsed = ParseRate(goal.rate);
    if (!parsed.ok()) return FlagError("--rate", parsed.status().message());
    rate = *parsed;
  }
  const bool fixed_rate = !goal.stroke.empty() && !rate.max;
  if (!fixed_rate && (!goal.profile.empty() || !goal.ramp_fraction.empty())) {
    return absl::InvalidArgumentError(
        "--profile and --ramp-fraction shape a fixed-rate plan: give --rate HZ and --stroke");
  }
  if (goal.stroke.empty()) {
    if (rate.max) return FlagError("--rate", "max needs --stroke");
    request.mutable_stroke_for_rate()->set_cycle_hz(rate.cycle_hz);
    return request;
  }
  absl::StatusOr<double> stroke = FlagQuantity("--stroke", goal.stroke, Quantity::kLength);
  if (!stroke.ok()) return stroke.status();
  if (!fixed_rate && goal.allow_shorter_stroke) {
    return FlagError("--allow-shorter-stroke", "is for a fixed rate: give --stroke and --rate HZ");
  }
  if (!fixed_rate) {
    request.mutable_max_rate()->set_stroke_m(*stroke);
    if (!goal.duty.empty()) {
      v1::Duty* duty = request.mutable_max_rate()->mutable_duty();
      if (Lower(goal.duty) == "continuous") {
        duty->set_continuous(true);
      } else {
        absl::StatusOr<double> seconds = FlagQuantity("--duty", goal.duty, Quantity::kDurationS);
        if (!seconds.ok()) {
          return FlagError("--duty",
                           absl::StrCat("'", goal.duty, "': 'continuous' or a duration, e.g. 2h"));
        }
        duty->set_duration_s(*seconds);
      }
    }
    return request;
  }
  if (!goal.duty.empty()) {
    return FlagError("--duty", "is for a max rate (--stroke without --rate HZ)");
  }
  v1::FixedRateGoal* fixed = request.mutable_fixed_rate();
  fixed->set_stroke_m(*stroke);
  fixed->set_allow_shorter_stroke(goal.allow_shorter_stroke);
  fixed->set_cycle_hz(rate.cycle_hz);
  if (!goal.profile.empty()) {
    absl::StatusOr<v1::ProfileShape> profile = ParseProfile(goal.profile);
    if (!profile.ok()) return profile.status();
    fixed->set_profile(*profile);
  }
  if (!goal.ramp_fraction.empty()) {
    double fraction = 0.0;
    if (!absl::SimpleAtod(absl::StripAsciiWhitespace(goal.ramp_fraction), &fraction)) {
      return FlagError("--ramp-fraction",
                       absl::StrCat("'", goal.ramp_fraction, "': expected a number"));
    }
    fixed->set_ramp_fraction(fraction);
  }
  return request;
}

absl::StatusOr<v1::ExecuteRequest> BuildExecuteRequest(const ExecuteFlags& flags) {
  v1::ExecuteRequest request;
  if (flags.cycles < 1) return FlagError("--cycles", "required, >= 1");
  request.set_cycles(flags.cycles);
  request.set_axis(flags.axis);
  request.set_idempotency_key(flags.idempotency_key);
  request.set_detach(flags.detach);
  v1::StopConditions& stop_if = *request.mutable_stop_if();
  const struct {
    const char* flag;
    const std::string& text;
    Quantity quantity;
    void (v1::StopConditions::*set)(double);
  } limits[] = {
      {"--stop-if-rate-drift", flags.stop_if_rate_drift, Quantity::kFraction,
       &v1::StopConditions::set_rate_drift_fraction},
      {"--stop-if-following-error", flags.stop_if_following_error, Quantity::kLength,
       &v1::StopConditions::set_max_following_error_m},
      {"--stop-if-peak-torque", flags.stop_if_peak_torque, Quantity::kTorque,
       &v1::StopConditions::set_max_peak_torque_n_m},
      {"--max-duration", flags.max_duration, Quantity::kDurationS,
       &v1::StopConditions::set_max_duration_s},
      {"--stop-if-rms-over-rated", flags.stop_if_rms_over_rated, Quantity::kDurationS,
       &v1::StopConditions::set_rms_over_rated_s},
  };
  for (const auto& limit : limits) {
    if (limit.text.empty()) continue;
    absl::StatusOr<double> value = FlagQuantity(limit.flag, limit.text, limit.quantity);
    if (!value.ok()) return value.status();
    (stop_if.*limit.set)(*value);
  }
  if (flags.drift_baseline < 0) return FlagError("--drift-baseline", ">= 1 cycles");
  if (flags.drift_baseline > 0 && flags.stop_if_rate_drift.empty()) {
    return FlagError("--drift-baseline", "only with --stop-if-rate-drift");
  }
  stop_if.set_drift_baseline_cycles(static_cast<uint32_t>(flags.drift_baseline));
  if (flags.full_rate_cycles < 0) return FlagError("--full-rate-cycles", ">= 1 cycles");
  request.mutable_record()->set_keep_all_telemetry(flags.keep_all_telemetry);
  request.mutable_record()->set_full_rate_cycles(static_cast<uint32_t>(flags.full_rate_cycles));
  if (!flags.telemetry_rate.empty()) {
    absl::StatusOr<double> hz =
        FlagQuantity("--telemetry-rate", flags.telemetry_rate, Quantity::kRate);
    if (!hz.ok()) return hz.status();
    request.set_telemetry_hz(*hz);
  }
  const GoalFlags& goal = flags.plan.goal;
  if (goal.predict) {
    return FlagError("--predict",
                     "is for plan; execute takes --counts, --vel-limit, "
                     "--acc-limit directly");
  }
  if (AnyVendorFlag(goal)) {
    if (!goal.stroke.empty() || !goal.rate.empty()) {
      return absl::InvalidArgumentError(
          "execute takes either vendor settings (--counts, --vel-limit, --acc-limit) or a plan "
          "(--stroke, --rate), not both");
    }
    v1::PlanOptions options;
    if (absl::Status s = ApplyOptions(flags.plan.options, &options); !s.ok()) return s;
    absl::StatusOr<v1::VendorSettings> vendor = BuildVendorSettings(goal, options);
    if (!vendor.ok()) return vendor.status();
    *request.mutable_vendor_settings() = *vendor;
    return request;
  }
  absl::StatusOr<v1::PlanRequest> plan = BuildPlanRequest(flags.plan);
  if (!plan.ok()) return plan.status();
  *request.mutable_plan() = *std::move(plan);
  return request;
}

absl::StatusOr<v1::CalibrateRequest> BuildCalibrateRequest(const CalibrateFlags& flags) {
  v1::CalibrateRequest request;
  if (absl::Status s = ApplyStage(flags.stage, request.mutable_stage()); !s.ok()) return s;
  if (absl::Status s = ApplyOptions(flags.options, request.mutable_options()); !s.ok()) return s;
  absl::StatusOr<v1::VendorSettings> vendor = BuildVendorSettings(flags.goal, request.options());
  if (!vendor.ok()) return vendor.status();
  *request.mutable_vendor_settings() = *vendor;
  if (flags.measured_rate.empty()) return FlagError("--measured-rate", "required, e.g. 2.5hz");
  absl::StatusOr<RateSpec> rate = ParseRate(flags.measured_rate);
  if (!rate.ok()) return FlagError("--measured-rate", rate.status().message());
  if (rate->max) return FlagError("--measured-rate", "a measured rate, not max");
  request.set_measured_cycle_hz(rate->cycle_hz);
  if (!flags.strokes.empty()) {
    absl::StatusOr<ValueSet> strokes = ParseValueSet(flags.strokes, Quantity::kLength);
    if (!strokes.ok()) return FlagError("--strokes", strokes.status().message());
    absl::StatusOr<std::vector<double>> values = ValuesOf(*strokes, 1000);
    if (!values.ok()) return FlagError("--strokes", values.status().message());
    for (double stroke : *values) request.add_strokes_m(stroke);
  }
  request.set_axis(flags.axis);
  if (flags.save && flags.axis.empty()) {
    return FlagError("--save", "needs --axis, the axis the settings ran on");
  }
  request.set_save(flags.save);
  return request;
}

absl::StatusOr<v1::SweepRequest> BuildSweepRequest(const SweepFlags& flags) {
  v1::SweepRequest request;
  if (absl::Status s = ApplyStage(flags.stage, request.mutable_stage()); !s.ok()) return s;
  if (absl::Status s = ApplyOptions(flags.options, request.mutable_options()); !s.ok()) return s;
  if (flags.strokes.empty()) return FlagError("--strokes", "required (start:stop:step or a,b,c)");
  absl::StatusOr<ValueSet> strokes = ParseValueSet(flags.strokes, Quantity::kLength);
  if (!strokes.ok()) return FlagError("--strokes", strokes.status().message());
  if (strokes->range.has_value()) {
    request.mutable_stroke_range()->set_start(strokes->range->start);
    request.mutable_stroke_range()->set_stop(strokes->range->stop);
    request.mutable_stroke_range()->set_step(strokes->range->step);
  } else {
    for (double stroke : strokes->values) request.add_strokes_m(stroke);
  }
  if (!flags.loads.empty()) {
    absl::StatusOr<ValueSet> loads = ParseValueSet(flags.loads, Quantity::kMass);
    if (!loads.ok()) return FlagError("--loads", loads.status().message());
    absl::StatusOr<std::vector<double>> values = ValuesOf(*loads);
    if (!values.ok()) return FlagError("--loads", values.status().message());
    for (double load : *values) request.add_loads_kg(load);
  }
  for (absl::string_view motor : absl::StrSplit(flags.motors, ',', absl::SkipWhitespace())) {
    request.add_motors(std::string(absl::StripAsciiWhitespace(motor)));
  }
  bool fixed_rate = false;
  if (!flags.rate.empty()) {
    absl::StatusOr<RateSpec> rate = ParseRate(flags.rate);
    if (!rate.ok()) return FlagError("--rate", rate.status().message());
    fixed_rate = !rate->max;
    if (fixed_rate) request.set_cycle_hz(rate->cycle_hz);
  }
  if (flags.allow_shorter_stroke && !fixed_rate) {
    return FlagError("--allow-shorter-stroke", "fixed-rate sweeps only: add --rate HZ");
  }
  request.set_allow_shorter_stroke(flags.allow_shorter_stroke);
  for (absl::string_view name : absl::StrSplit(flags.profiles, ',', absl::SkipWhitespace())) {
    if (!fixed_rate) {
      return FlagError("--profiles", "fixed-rate sweeps only: add --rate HZ");
    }
    absl::StatusOr<v1::ProfileShape> profile = ParseProfile(name);
    if (!profile.ok()) return FlagError("--profiles", profile.status().message());
    request.add_profiles(*profile);
  }
  if (flags.execute) {
    if (fixed_rate) return FlagError("--execute", "runs max-rate sweeps only (no --rate HZ)");
    if (flags.cycles < 1) return FlagError("--cycles", "required with --execute, >= 1");
    request.set_execute(true);
    request.set_cycles(flags.cycles);
  } else if (flags.cycles != 0) {
    return FlagError("--cycles", "only with --execute");
  }
  request.set_axis(flags.axis);
  request.set_paper_columns_only(flags.paper_columns_only);
  request.set_per_point_events(flags.per_point_events);
  request.set_batch_bytes(flags.batch_bytes);
  return request;
}

absl::StatusOr<v1::StopRequest> BuildStopRequest(const std::string& axis, const std::string& kind,
                                                 bool clear) {
  v1::StopRequest request;
  request.set_axis(axis);
  if (clear) {
    if (!kind.empty()) return FlagError("--clear", "clears a latch instead of stopping: no --kind");
    request.set_clear(true);
    return request;
  }
  const std::string name = Lower(kind);
  if (name.empty() || name == "ramp") {
    request.set_kind(v1::StopRequest::KIND_RAMP);
  } else if (name == "abrupt") {
    request.set_kind(v1::StopRequest::KIND_ABRUPT);
  } else if (name == "estop") {
    request.set_kind(v1::StopRequest::KIND_ESTOP);
  } else {
    return FlagError("--kind", absl::StrCat("'", kind, "': expected ramp, abrupt or estop"));
  }
  return request;
}

}  // namespace shuttle::cli
