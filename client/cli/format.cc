// shuttle.v1 messages to JSON and Tables.
#include "cli/format.h"

#include <google/protobuf/util/json_util.h>

#include <algorithm>
#include <string>
#include <vector>

#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "absl/strings/strip.h"
#include "shuttle/wire/enum_label.h"

namespace shuttle::cli {
namespace {

bool IsFixedRateBranch(v1::Branch branch) {
  return branch == v1::BRANCH_REAL_TORQUE || branch == v1::BRANCH_MAX_TO_REAL;
}

using wire::EnumLabel;

}  // namespace

std::string MessageJson(const google::protobuf::Message& message, bool pretty) {
  google::protobuf::util::JsonPrintOptions options;
  options.add_whitespace = pretty;
  options.always_print_primitive_fields = true;
  options.preserve_proto_field_names = true;
  std::string json;
  const auto status = google::protobuf::util::MessageToJsonString(message, &json, options);
  if (!status.ok()) {
    // Only a message holding an Any of an unknown type fails; shuttle.v1 has none.
    return absl::StrCat("{\"json_error\":", JsonString(status.ToString()), "}");
  }
  while (!json.empty() && absl::ascii_isspace(static_cast<unsigned char>(json.back()))) {
    json.pop_back();
  }
  return json;
}

std::string JsonString(absl::string_view text) {
  std::string out = "\"";
  for (const char c : text) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\r':
        out += "\\r";
        break;
      case '\t':
        out += "\\t";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          out += absl::StrFormat("\\u%04x", static_cast<unsigned char>(c));
        } else {
          out += c;
        }
    }
  }
  out += "\"";
  return out;
}

Table PlanTable(const v1::PlanResponse& plan, bool details) {
  Table table;
  std::vector<Cell> row;
  const auto add = [&](const char* column, Cell cell) {
    table.columns.push_back(column);
    row.push_back(std::move(cell));
  };
  if (plan.has_recommendation()) {
    const v1::Recommendation& r = plan.recommendation();
    if (r.stroke_shortfall_m() > 0.0) add("stroke_shortfall_m", r.stroke_shortfall_m());
    const v1::VendorSettings& s = r.vendor_settings();
    add("recommendation", EnumLabel(r.kind()));
    add("recommended_stroke_m", r.stroke_m());
    add("recommended_distance_counts", s.distance_counts());
    add("recommended_vel_limit_rpm", s.vel_limit_rpm());
    add("recommended_acc_limit_rpm_s", s.acc_limit_rpm_s());
    add("recommended_dwell_ms", s.dwell_ms());
    add("recommended_predicted_cycle_hz", r.predicted_cycle_hz());
    add("recommended_predicted_cycle_hz_low", r.predicted_cycle_hz_low());
    add("recommended_predicted_cycle_hz_high", r.predicted_cycle_hz_high());
    add("recommended_followable", r.followable());
    add("recommended_thermal_continuous", r.thermal_continuous());
    add("recommended_thermal_time_allowed_s",
        r.thermal_continuous() ? Cell() : Cell(r.thermal_time_allowed_s()));
    add("recommended_binding", EnumLabel(r.binding().limit()));
    add("recommended_per_move_overhead_ms", r.per_move_overhead_ms());
    if (plan.has_axis()) {
      // What a plan for an axis took from it.
      const v1::PlanAxis& a = plan.axis();
      add("axis", a.name());
      add("axis_stage", a.stage());
      add("axis_drive_timing", a.drive_timing_source());
      add("axis_calibration", a.calibrated()
                                  ? Cell(absl::StrCat(a.calibration_source(), " (",
                                                      a.calibration_created_at(), ")"))
                                  : Cell("none"));
    }
    add("why", r.why());
    // What the answer rests on that nobody gave (issue 25, item 4).
    std::vector<std::string> assumed;
    for (const v1::Assumption& a : plan.assumptions()) {
      assumed.push_back(absl::StrCat(a.name(), " = ", absl::StrFormat("%g", a.value()), " ", a.unit(),
                                     " (", a.source(), ")"));
    }
    if (!assumed.empty()) add("assumed", absl::StrJoin(assumed, "; "));
    if (!details) {
      add("warnings", absl::StrJoin(plan.warnings(), " "));  // each a sentence
      table.AddRow(std::move(row));
      return table;
    }
  }
  const v1::VendorSettings& vendor = plan.vendor_settings();
  // Beside the recommendation: the plan's trajectory, named, and each
  // other rate under a name that says whose it is.
  add("trajectory", plan.trajectory_name());
  add("branch", EnumLabel(plan.branch()));
  add("mode", EnumLabel(plan.mode()));
  add("trajectory_stroke_m", plan.stroke_m());
  add("trajectory_cycle_hz", plan.cycle_hz());
  // vendor_settings: the goal's own settings (the max trajectory's, the
  // gentlest that keep a rate, the duty's, the given ones).
  add("goal_settings_predicted_cycle_hz", plan.predicted_cycle_hz());
  if (plan.has_drive_overhead()) {
    add("predicted_cycle_hz_low", plan.predicted_cycle_hz_low());
    add("predicted_cycle_hz_high", plan.predicted_cycle_hz_high());
    add("per_move_overhead_ms", plan.per_move_overhead_ms());
  }
  add("trajectory_peak_rpm", plan.peak_rpm());
  add("distance_counts", vendor.distance_counts());
  add("vel_limit_rpm", vendor.vel_limit_rpm());
  add("acc_limit_rpm_s", vendor.acc_limit_rpm_s());
  add("dwell_ms", vendor.dwell_ms());
  add("binding", EnumLabel(plan.binding().limit()));
  add("binding_at_speed_rpm", plan.binding().at_speed_rpm());
  add("reaches_speed_cap", plan.reaches_speed_cap());
  add("leans_on_torque_floor", plan.leans_on_torque_floor());
  add("effective_inertia_kg_m2", plan.effective_inertia_kg_m2());
  if (IsFixedRateBranch(plan.branch())) {
    add("desired_peak_rpm", plan.desired_peak_rpm());
    add("max_trajectory_peak_rpm", plan.max_trajectory_peak_rpm());
    add("max_trajectory_stroke_m", plan.max_trajectory_stroke_m());
    add("end_position_drift_m", plan.end_position_drift_m());
    add("end_velocity_drift_m_s", plan.end_velocity_drift_m_s());
    add("trajectory_peak_motor_torque_n_m", plan.peak_motor_torque_n_m());
    add("trajectory_rms_motor_torque_n_m", plan.rms_motor_torque_n_m());
    add("capped_nodes", plan.capped_nodes());
  }
  if (plan.branch() == v1::BRANCH_VENDOR_PREDICTION || plan.move_time_s() != 0.0) {
    add("move_time_s", plan.move_time_s());
    add("commanded_move_time_s", plan.commanded_move_time_s());
  }
  if (plan.has_time_optimal()) {
    const v1::TimeOptimal& t = plan.time_optimal();
    add("time_optimal_cycle_hz", t.cycle_hz());
    add("symmetric_cycle_hz", t.symmetric_cycle_hz());
    add("paper_method_cycle_hz", t.paper_method_cycle_hz());
    add("time_optimal_gain_over_symmetric", t.gain_over_symmetric());
    add("time_optimal_peak_rpm", t.peak_speed_rpm());
    add("time_optimal_switch_position_m", t.switch_position_m());
    add("time_optimal_binding", EnumLabel(t.binding().limit()));
  }
  if (plan.has_feasible_settings()) {
    const v1::FeasibleSettings& f = plan.feasible_settings();
    add("feasible_cycle_hz", f.cycle_hz());
    add("feasible_vel_limit_rpm", f.vendor_settings().vel_limit_rpm());
    add("feasible_acc_limit_rpm_s", f.vendor_settings().acc_limit_rpm_s());
    add("feasible_shortfall", f.shortfall());
    add("feasible_binding_at_speed_rpm", f.binding().at_speed_rpm());
  }
  if (plan.has_followability()) {
    const v1::Followability& f = plan.followability();
    add("followable", f.followable());
    add("acceleration_margin_rpm_s", f.acceleration_margin_rpm_s());
    if (!f.followable()) {
      add("fails_from_rpm", f.first_failing_speed_rpm());
      add("fails_until_rpm", f.failing_until_rpm());
    }
  }
  if (plan.has_periodic()) {
    const v1::PeriodicPlan& p = plan.periodic();
    add("periodic_stroke_m", p.stroke_m());
    add("periodic_peak_rpm", p.peak_rpm());
    add("periodic_rms_motor_torque_n_m", p.rms_motor_torque_n_m());
    add("periodic_binding", EnumLabel(p.binding().limit()));
  }
  if (plan.has_thermal()) {
    const v1::Thermal& t = plan.thermal();
    // Of the cycle the recommended settings run (the recommendation's own).
    add("settings_rms_torque_n_m", t.rms_torque_n_m());
    add("rated_torque_n_m", t.rated_torque_n_m());
    add("thermal_load", t.thermal_load());
    add("thermal_continuous", t.continuous());
    add("thermal_time_allowed_s", t.continuous() ? Cell() : Cell(t.time_allowed_s()));
  }
  if (plan.has_energy()) {
    const v1::Energy& e = plan.energy();
    add("energy_per_cycle_j", e.net_electrical_j());
    add("motoring_work_j", e.motoring_work_j());
    add("regenerated_work_j", e.regenerated_work_j());
    add("regenerated_share", e.regenerated_share());
    add("mean_electrical_power_w", e.mean_electrical_power_w());
  }
  add("branch_reason", plan.branch_reason());
  add("warnings", absl::StrJoin(plan.warnings(), " "));  // each a sentence
  table.AddRow(std::move(row));
  return table;
}

Table TrajectoryTable(const v1::PlanResponse& plan) {
  const v1::Trajectory& result = plan.trajectory();
  const v1::Trajectory& desired = plan.desired();
  const bool with_desired =
      desired.time_s_size() > 0 && desired.time_s_size() == result.time_s_size();
  Table table;
  table.columns = {"time_s",         "position_m",       "velocity_m_s", "acceleration_m_s2",
                   "net_torque_n_m", "motor_torque_n_m", "speed_rpm"};
  if (with_desired) {
    for (const char* column : {"desired_position_m", "desired_velocity_m_s",
                               "desired_acceleration_m_s2", "desired_motor_torque_n_m"}) {
      table.columns.push_back(column);
    }
  }
  const auto at = [](const google::protobuf::RepeatedField<double>& values, int i) -> Cell {
    if (i < values.size()) return values[i];
    return Cell();
  };
  for (int i = 0; i < result.time_s_size(); ++i) {
    std::vector<Cell> row = {at(result.time_s(), i),         at(result.position_m(), i),
                             at(result.velocity_m_s(), i),   at(result.acceleration_m_s2(), i),
                             at(result.net_torque_n_m(), i), at(result.motor_torque_n_m(), i),
                             at(result.speed_rpm(), i)};
    if (with_desired) {
      row.push_back(at(desired.position_m(), i));
      row.push_back(at(desired.velocity_m_s(), i));
      row.push_back(at(desired.acceleration_m_s2(), i));
      row.push_back(at(desired.motor_torque_n_m(), i));
    }
    table.AddRow(std::move(row));
  }
  return table;
}

Table ExecuteSummaryTable(const v1::ExecuteSummary& summary) {
  Table table;
  table.columns = {"run_id",
                   "axis",
                   "stop_reason",
                   "completed_cycles",
                   "requested_cycles",
                   "measured_cycle_hz",
                   "predicted_cycle_hz",
                   "predicted_cycle_hz_low",
                   "predicted_cycle_hz_high",
                   "per_move_overhead_ms",
                   "rate_error",
                   "max_following_error_m",
                   "peak_torque_n_m",
                   "telemetry_samples",
                   "telemetry_dropped",
                   "axis_state",
                   "limit",
                   "limit_cycle",
                   "detail"};
  table.AddRow({summary.run_id(), summary.axis(), EnumLabel(summary.stop_reason()),
                summary.completed_cycles(), summary.requested_cycles(), summary.measured_cycle_hz(),
                summary.predicted_cycle_hz(), summary.predicted_cycle_hz_low(),
                summary.predicted_cycle_hz_high(), summary.per_move_overhead_ms(),
                summary.rate_error(), summary.max_following_error_m(), summary.peak_torque_n_m(),
                summary.telemetry_samples(), summary.telemetry_dropped(),
                EnumLabel(summary.axis_state()), summary.limit().limit(),
                summary.has_limit() ? std::to_string(summary.limit().cycle()) : std::string(),
                summary.detail()});
  return table;
}

Table AcceptedTable(const v1::Accepted& accepted) {
  Table table;
  table.columns = {"run_id", "axis", "replayed", "predicted_cycle_hz", "predicted_cycle_hz_low",
                   "predicted_cycle_hz_high"};
  table.AddRow({accepted.run_id(), accepted.axis(), accepted.replayed(),
                accepted.predicted_cycle_hz(), accepted.predicted_cycle_hz_low(),
                accepted.predicted_cycle_hz_high()});
  return table;
}

SweepColumns SweepColumnsFor(const v1::SweepRequest& request) {
  SweepColumns columns;
  const bool full = !request.paper_columns_only();
  const bool fixed_rate = request.cycle_hz() > 0.0;
  columns.executed = request.execute();
  columns.time_optimal = full && !fixed_rate;
  columns.periodic = full && fixed_rate;
  columns.fixed_rate = fixed_rate;
  columns.checks = full;
  return columns;
}

std::vector<std::string> SweepHeader(const SweepColumns& layout) {
  std::vector<std::string> columns = {"index", "motor", "profile", "stroke_m"};
  const auto add = [&](std::initializer_list<const char*> names) {
    for (const char* name : names) columns.push_back(name);
  };
  if (layout.fixed_rate) add({"requested_stroke_m", "stroke_shortfall_m"});
  add({"load_kg", "cycle_hz", "predicted_cycle_hz"});
  if (layout.executed) add({"measured_cycle_hz", "executed", "run_id"});
  add({"predicted_cycle_hz_low", "predicted_cycle_hz_high", "per_move_overhead_ms"});
  add({"distance_counts", "vel_limit_rpm", "acc_limit_rpm_s", "dwell_ms", "binding"});
  if (layout.time_optimal) {
    add({"paper_method_cycle_hz", "symmetric_cycle_hz", "time_optimal_cycle_hz",
         "feasible_cycle_hz", "feasible_vel_limit_rpm", "feasible_acc_limit_rpm_s"});
  }
  if (layout.periodic) add({"periodic_stroke_m"});
  if (layout.checks) {
    add({"rms_torque_n_m", "rated_torque_n_m", "thermal_continuous", "thermal_time_allowed_s",
         "energy_per_cycle_j", "regenerated_share"});
  }
  columns.push_back("error");
  return columns;
}

std::vector<Cell> SweepRow(const v1::SweepPoint& point, const SweepColumns& layout) {
  std::vector<Cell> row;
  row.reserve(32);
  struct ToCell {
    std::vector<Cell>& row;
    void operator()(double v) { row.emplace_back(v); }
    void operator()(int64_t v) { row.emplace_back(v); }
    void operator()(absl::string_view v) { row.emplace_back(v); }
    void operator()(bool v) { row.emplace_back(v); }
    void operator()(std::monostate) { row.emplace_back(); }
  };
  VisitSweepRow(point, layout, ToCell{row});
  return row;
}

Table SweepTable(const std::vector<v1::SweepPoint>& points, const SweepColumns& layout) {
  Table table;
  table.columns = SweepHeader(layout);
  for (const v1::SweepPoint& point : points) table.AddRow(SweepRow(point, layout));
  return table;
}

Table StageTable(const v1::StageDescription& stage) {
  const v1::StageModel& model = stage.stage();
  const auto optional = [](bool has, double value) -> Cell {
    if (has) return value;
    return Cell();
  };
  Table table;
  table.columns = {"axis",
                   "backend",
                   "axis_state",
                   "busy",
                   "fault",
                   "stage_name",
                   "motor",
                   "load_kg",
                   "platform_mass_kg",
                   "lead_m",
                   "screw_diameter_m",
                   "screw_length_m",
                   "motor_max_speed_rpm",
                   "encoder_counts_per_rev",
                   "rail_friction_coefficient",
                   "travel_m",
                   "effective_inertia_kg_m2",
                   "coulomb_torque_n_m",
                   "torque_floor_n_m",
                   "max_vel_limit_rpm",
                   "max_acc_limit_rpm_s",
                   "axes",
                   "motors",
                   "stages",
                   "ras_delay_ms",
                   "move_done_verify_ms",
                   "in_range_window_counts",
                   "drive_timing_source",
                   "calibrated_overhead_ms",
                   "calibrated_at",
                   "calibration_source",
                   "record_free_bytes",
                   "record_free_hours"};
  table.AddRow(
      {stage.axis(),
       stage.backend(),
       EnumLabel(stage.axis_state()),
       stage.busy(),
       stage.fault(),
       model.stage_name(),
       model.motor().catalog_name(),
       optional(model.has_load_kg(), model.load_kg()),
       optional(model.has_platform_mass_kg(), model.platform_mass_kg()),
       optional(model.screw().has_lead_m(), model.screw().lead_m()),
       optional(model.screw().has_diameter_m(), model.screw().diameter_m()),
       optional(model.screw().has_length_m(), model.screw().length_m()),
       optional(model.motor().has_max_speed_rpm(), model.motor().max_speed_rpm()),
       optional(model.motor().has_encoder_counts_per_rev(), model.motor().encoder_counts_per_rev()),
       optional(model.has_rail_friction_coefficient(), model.rail_friction_coefficient()),
       stage.travel_m(),
       stage.effective_inertia_kg_m2(),
       stage.coulomb_torque_n_m(),
       optional(model.has_torque_floor_n_m(), model.torque_floor_n_m()),
       stage.max_vel_limit_rpm(),
       stage.max_acc_limit_rpm_s(),
       absl::StrJoin(stage.axes(), " "),
       absl::StrJoin(stage.motors(), " "),
       absl::StrJoin(stage.stages(), " "),
       stage.drive_timing().ras_delay_ms(),
       stage.drive_timing().move_done_verify_ms(),
       stage.drive_timing().in_range_window_counts(),
       stage.drive_timing().source(),
       stage.has_calibration() ? Cell(stage.calibration().per_move_overhead_ms()) : Cell(),
       stage.calibration().created_at(),
       stage.calibration().source(),
       static_cast<int64_t>(stage.record_free_bytes()),
       stage.record_free_hours()});
  return table;
}

Table StopTable(const v1::StopResponse& response) {
  Table table;
  table.columns = {"axis_state"};
  table.AddRow({EnumLabel(response.axis_state())});
  return table;
}

Table RunsTable(const std::vector<v1::Run>& runs) {
  Table table;
  table.columns = {"run_id",
                   "axis",
                   "state",
                   "created_at",
                   "finished_at",
                   "completed_cycles",
                   "requested_cycles",
                   "measured_cycle_hz",
                   "predicted_cycle_hz",
                   "stop_reason",
                   "telemetry_samples",
                   "distance_counts",
                   "vel_limit_rpm",
                   "acc_limit_rpm_s",
                   "dwell_ms",
                   "per_move_overhead_ms",
                   "recent_cycle_hz",
                   "elapsed_s",
                   "remaining_s",
                   "segments"};
  for (const v1::Run& run : runs) {
    const v1::ExecuteSummary& summary = run.summary();
    // A running run's summary is the accepted one: its progress is live.
    const v1::RunProgress& progress = run.progress();
    const bool running = run.state() == v1::RUN_STATE_RUNNING;
    const v1::VendorSettings& ran = summary.vendor_settings();
    const bool known = summary.has_vendor_settings();  // runs recorded before it was kept: none
    table.AddRow(
        {run.run_id(), run.axis(), EnumLabel(run.state()), run.created_at(), run.finished_at(),
         running ? Cell(progress.completed_cycles()) : Cell(summary.completed_cycles()),
         summary.requested_cycles(),
         running ? Cell(progress.measured_cycle_hz()) : Cell(summary.measured_cycle_hz()),
         summary.predicted_cycle_hz(), EnumLabel(summary.stop_reason()), run.telemetry_samples(),
         known ? Cell(ran.distance_counts()) : Cell(), known ? Cell(ran.vel_limit_rpm()) : Cell(),
         known ? Cell(ran.acc_limit_rpm_s()) : Cell(), known ? Cell(ran.dwell_ms()) : Cell(),
         known ? Cell(summary.per_move_overhead_ms()) : Cell(), progress.recent_cycle_hz(),
         progress.elapsed_s(), progress.remaining_s(), run.segments_size()});
  }
  return table;
}

Table CyclesTable(const std::vector<v1::CycleCompleted>& cycles) {
  Table table;
  table.columns = {"cycle",          "start_time_s",    "period_s",       "min_position_m",
                   "max_position_m", "peak_speed_m_s",  "peak_torque_n_m", "rms_torque_n_m",
                   "max_following_error_m", "alerts", "rms_speed_m_s"};
  for (const v1::CycleCompleted& c : cycles) {
    table.AddRow({c.cycle(), c.start_time_s(), c.period_s(), c.min_position_m(),
                  c.max_position_m(), c.peak_speed_m_s(), c.peak_torque_n_m(), c.rms_torque_n_m(),
                  c.max_following_error_m(), AlertNames(c.alerts()), c.rms_speed_m_s()});
  }
  return table;
}

Table CalibrateTable(const v1::CalibrateResponse& c) {
  Table table;
  table.columns = {"stroke_m",          "distance_counts",      "predicted_cycle_hz",
                   "modelled_cycle_hz", "per_move_overhead_ms", "modelled_overhead_ms",
                   "saved_at"};
  for (const v1::StrokePrediction& p : c.predictions()) {
    table.AddRow({p.stroke_m(), p.distance_counts(), p.predicted_cycle_hz(), p.modelled_cycle_hz(),
                  c.per_move_overhead_ms(), c.modelled_overhead_ms(), c.saved().created_at()});
  }
  return table;
}

Table CalibrationsTable(const v1::ListCalibrationsResponse& list) {
  Table table;
  table.columns = {"axis", "per_move_overhead_ms", "created_at", "source", "distance_counts",
                   "vel_limit_rpm", "acc_limit_rpm_s", "dwell_ms"};
  for (const v1::Calibration& c : list.calibrations()) {
    const v1::VendorSettings& v = c.vendor_settings();
    table.AddRow({c.axis(), c.per_move_overhead_ms(), c.created_at(), c.source(),
                  v.distance_counts(), v.vel_limit_rpm(), v.acc_limit_rpm_s(), v.dwell_ms()});
  }
  return table;
}

Table IdentifyTable(const v1::IdentifyResponse& fit) {
  Table table;
  std::vector<Cell> row;
  const auto add = [&](const std::string& column, Cell cell) {
    table.columns.push_back(column);
    row.push_back(std::move(cell));
  };
  const auto estimate = [&](const char* name, const v1::ParameterEstimate& e, double model) {
    add(name, e.value());
    add(absl::StrCat(name, "_ci95_low"), e.ci95_low());
    add(absl::StrCat(name, "_ci95_high"), e.ci95_high());
    add(absl::StrCat("model_", name), model);
  };
  add("run_id", fit.run_id());
  add("axis", fit.axis());
  estimate("effective_inertia_kg_m2", fit.effective_inertia_kg_m2(),
           fit.model_effective_inertia_kg_m2());
  estimate("viscous_damping_n_m_s_per_rad", fit.viscous_damping_n_m_s_per_rad(),
           fit.model_viscous_damping_n_m_s_per_rad());
  estimate("coulomb_torque_n_m", fit.coulomb_torque_n_m(), fit.model_coulomb_torque_n_m());
  add("residual_rms_n_m", fit.residual_rms_n_m());
  add("r_squared", fit.r_squared());
  add("samples_used", fit.samples_used());
  add("samples_trimmed", fit.samples_trimmed());
  add("condition_number", fit.condition_number());
  add("measured_cycle_hz", fit.measured_cycle_hz());
  add("model_predicted_cycle_hz", fit.model_predicted_cycle_hz());
  add("model_rate_error", fit.model_rate_error());
  add("identified_predicted_cycle_hz", fit.identified_predicted_cycle_hz());
  add("identified_rate_error", fit.identified_rate_error());
  add("warnings", absl::StrJoin(fit.warnings(), "; "));
  table.AddRow(std::move(row));
  return table;
}

std::string AlertNames(uint32_t alerts) {
  std::vector<std::string> names;
  const google::protobuf::EnumDescriptor* bits = v1::AlertBit_descriptor();
  uint32_t named = 0;
  for (int i = 0; i < bits->value_count(); ++i) {
    const auto bit = static_cast<uint32_t>(bits->value(i)->number());
    if (bit == 0 || (alerts & bit) == 0) continue;
    named |= bit;
    names.push_back(absl::AsciiStrToLower(absl::StripPrefix(bits->value(i)->name(), "ALERT_BIT_")));
  }
  if (alerts & ~named) names.push_back(absl::StrCat("0x", absl::Hex(alerts & ~named)));
  return absl::StrJoin(names, "|");
}

Table TelemetryTable(const v1::Run& run) {
  Table table;
  table.columns = {"time_s",     "position_m",           "velocity_m_s",
                   "torque_n_m", "commanded_position_m", "alerts"};
  for (const v1::TelemetrySample& sample : run.telemetry()) {
    table.AddRow({sample.time_s(), sample.position_m(), sample.velocity_m_s(), sample.torque_n_m(),
                  sample.commanded_position_m(), AlertNames(sample.alerts())});
  }
  return table;
}

}  // namespace shuttle::cli
