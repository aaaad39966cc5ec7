// Conversion of shuttle.v1 messages to the CLI's outputs: proto3 JSON with
// the proto field names (what outside scripts parse) and Tables for text and
// CSV. Column names are the proto field names, units included.
#pragma once

#include <cstdint>
#include <string>
#include <variant>
#include <vector>

#include "absl/strings/string_view.h"
#include "cli/table.h"
#include "shuttle/v1/motion.pb.h"
#include "shuttle/wire/enum_label.h"

namespace shuttle::cli {

// Returns `message` as proto3 JSON: proto field names, primitive fields
// always printed, enums as names; indented when `pretty`.
std::string MessageJson(const google::protobuf::Message& message, bool pretty = true);
// Returns a JSON array of the messages' JSON.
template <typename M>
std::string MessageJsonArray(const std::vector<M>& messages, bool pretty = true);
// Returns `text` as a JSON string literal, quotes included.
std::string JsonString(absl::string_view text);

// One row: what a plan recommends (the settings to program, their predicted
// rate and band, followability, heating, why) and, with `details` or when
// the plan has no recommendation, everything else it chose (branch, stroke,
// rates, the plan's own settings, binding, reports).
Table PlanTable(const v1::PlanResponse& plan, bool details = true);
// One row per sample of the plan's trajectory; desired_* columns when the
// plan has a desired profile of the same length (fixed rate).
Table TrajectoryTable(const v1::PlanResponse& plan);
// One row: an Execute's final summary.
Table ExecuteSummaryTable(const v1::ExecuteSummary& summary);
// A run accepted (a detached Execute's result): its id, axis and prediction.
Table AcceptedTable(const v1::Accepted& accepted);
// A sweep's columns, known from its request before any point arrives (so
// rows can be written as they come).
struct SweepColumns {
  bool executed = false;      // measured_cycle_hz, executed, run_id
  bool time_optimal = false;  // max-rate points with every report
  bool periodic = false;      // fixed-rate points with every report
  bool fixed_rate = false;    // requested_stroke_m, stroke_shortfall_m
  bool checks = false;        // thermal and energy (every report)
};
SweepColumns SweepColumnsFor(const v1::SweepRequest& request);
// The header: "stroke_m,load_kg,cycle_hz" side by side, "error" last.
std::vector<std::string> SweepHeader(const SweepColumns& layout);
// Calls `cell` with each cell of a point's row under SweepHeader(layout), in
// order, as a double, an int64_t, an absl::string_view, a bool, or
// std::monostate (an empty cell). SweepRow and the streaming CSV writer
// share it: the row's columns have one definition.
template <typename Visit>
void VisitSweepRow(const v1::SweepPoint& point, const SweepColumns& layout, Visit&& cell);
// One point's row under SweepHeader(layout).
std::vector<Cell> SweepRow(const v1::SweepPoint& point, const SweepColumns& layout);
// One row per point.
Table SweepTable(const std::vector<v1::SweepPoint>& points, const SweepColumns& layout);
// One row: an axis and its resolved stage.
Table StageTable(const v1::StageDescription& stage);
// One row: the axis state after a Stop.
Table StopTable(const v1::StopResponse& response);
// One row per run (newest first as the server sends them).
Table RunsTable(const std::vector<v1::Run>& runs);
// The names of the set bits of a TelemetrySample's alerts ("torque_saturated|
// tracking_error"; unknown bits in hex; "" for none).
std::string AlertNames(uint32_t alerts);
// One row per telemetry sample of a run.
Table TelemetryTable(const v1::Run& run);
// A run's cycle rows (ListCycles).
Table CyclesTable(const std::vector<v1::CycleCompleted>& cycles);
// One row: the fitted parameters with their 95 % intervals beside the model's,
// and the two predicted rates against the measured.
Table IdentifyTable(const v1::IdentifyResponse& fit);
// One row per re-predicted stroke, with the fitted overhead on each.
Table CalibrateTable(const v1::CalibrateResponse& calibration);
Table CalibrationsTable(const v1::ListCalibrationsResponse& list);


template <typename Visit>
void VisitSweepRow(const v1::SweepPoint& point, const SweepColumns& layout, Visit&& cell) {
  const auto count = [&](uint64_t n) { cell(static_cast<int64_t>(n)); };
  count(point.index());
  cell(absl::string_view(point.motor()));
  cell(absl::string_view(point.profile()));
  cell(point.stroke_m());
  if (layout.fixed_rate) {
    cell(point.requested_stroke_m());
    cell(point.stroke_shortfall_m());
  }
  cell(point.load_kg());
  cell(point.cycle_hz());
  cell(point.predicted_cycle_hz());
  if (layout.executed) {
    cell(point.measured_cycle_hz());
    cell(point.executed());
    cell(absl::string_view(point.run_id()));
  }
  cell(point.predicted_cycle_hz_low());
  cell(point.predicted_cycle_hz_high());
  cell(point.per_move_overhead_ms());
  const v1::VendorSettings& vendor = point.vendor_settings();
  cell(static_cast<int64_t>(vendor.distance_counts()));
  cell(vendor.vel_limit_rpm());
  cell(vendor.acc_limit_rpm_s());
  cell(vendor.dwell_ms());
  const std::string binding = wire::EnumLabel(point.binding().limit());
  cell(absl::string_view(binding));
  if (layout.time_optimal) {
    cell(point.paper_method_cycle_hz());
    cell(point.symmetric_cycle_hz());
    cell(point.time_optimal_cycle_hz());
    cell(point.feasible_cycle_hz());
    cell(point.feasible_settings().vel_limit_rpm());
    cell(point.feasible_settings().acc_limit_rpm_s());
  }
  if (layout.periodic) cell(point.periodic_stroke_m());
  if (layout.checks) {
    cell(point.rms_torque_n_m());
    cell(point.rated_torque_n_m());
    cell(point.thermal_continuous());
    if (point.thermal_continuous()) {
      cell(std::monostate());
    } else {
      cell(point.thermal_time_allowed_s());
    }
    cell(point.energy_per_cycle_j());
    cell(point.regenerated_share());
  }
  cell(absl::string_view(point.error()));
}

template <typename M>
std::string MessageJsonArray(const std::vector<M>& messages, bool pretty) {
  std::string out = "[";
  for (size_t i = 0; i < messages.size(); ++i) {
    out += (i == 0 ? "" : ",");
    if (pretty) out += "\n";
    out += MessageJson(messages[i], pretty);
  }
  if (pretty && !messages.empty()) out += "\n";
  out += "]";
  return out;
}

}  // namespace shuttle::cli
