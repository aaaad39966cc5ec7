// The sweep grid, its bounds, and each point's plan or execution.
#include "shuttle/server/plan/sweep.h"

#include <chrono>
#include <cmath>
#include <optional>
#include <vector>

#include "absl/strings/str_cat.h"
#include "shuttle/server/wire/conversion.h"
#include "shuttle/server/motion/execution.h"
#include "google/protobuf/util/json_util.h"
#include "shuttle/server/service/grpc_status.h"
#include "shuttle/base/quote.h"
#include "shuttle/server/plan/ordered_chunks.h"
#include "shuttle/server/plan/plan.h"
#include "shuttle/server/wire/plan_wire.h"
#include "shuttle/base/field_error.h"
#include "shuttle/base/status_macros.h"
#include "shuttle/wire/enum_label.h"

namespace shuttle::server {
namespace {

// Discards a sweep point's motion events; only its summary matters.
class NullSink final : public EventSink {
 public:
  bool Send(ExecutionEvent) override { return true; }
  bool TrySend(ExecutionEvent, bool& dropped) override {
    dropped = false;
    return true;
  }
};

// An executed point's run record: the ExecuteRequest it amounts to, a
// prediction of its settings on its stage (motor and load), so Identify (and
// people) read the settings and the model that predicted them.
std::string RunRecordJson(const ExecutionRequest& run, const v1::StageModel& stage) {
  v1::ExecuteRequest request;
  request.set_axis(run.axis);
  *request.mutable_plan()->mutable_stage() = stage;
  *request.mutable_plan()->mutable_predict()->mutable_vendor_settings() = ToWire(run.settings);
  request.set_cycles(run.cycles);
  std::string json;
  google::protobuf::util::JsonPrintOptions options;
  options.preserve_proto_field_names = true;
  (void)google::protobuf::util::MessageToJsonString(request, &json, options);
  return json;
}

absl::StatusOr<std::vector<double>> Strokes(const v1::SweepRequest& r) {
  std::vector<double> strokes(r.strokes_m().begin(), r.strokes_m().end());
  if (r.has_stroke_range()) {
    const v1::Range& range = r.stroke_range();
    if (!(std::isfinite(range.start()) && std::isfinite(range.stop()) &&
          std::isfinite(range.step()) && range.step() > 0 && range.stop() >= range.start())) {
      return base::InvalidField(
          "stroke_range",
          absl::StrCat("[", range.start(), ", ", range.stop(), ", step ", range.step(), "]"),
          "needs finite start <= stop and step > 0");
    }
    const double count = std::floor((range.stop() - range.start()) / range.step() + 1e-9) + 1;
    if (count > kMaxSweepAxisValues) {
      return base::InvalidField(
          "stroke_range",
          absl::StrCat(count, " strokes, more than the bound of ", kMaxSweepAxisValues));
    }
    for (int i = 0; i < static_cast<int>(count); ++i) {
      strokes.push_back(range.start() + i * range.step());
    }
  }
  if (strokes.empty()) {
    return base::InvalidField("strokes_m", "empty; give strokes_m or stroke_range");
  }
  if (strokes.size() > static_cast<size_t>(kMaxSweepAxisValues)) {
    return base::InvalidField(
        "strokes_m",
        absl::StrCat(strokes.size(), " strokes, more than the bound of ", kMaxSweepAxisValues));
  }
  return strokes;
}

// One (motor, load, profile) of the grid: its stage, resolved once, and the
// Plan call its strokes share.
struct SweepCell {
  size_t motor_index = 0;
  double load_kg = 0.0;  // [kg] as requested (the stage's when not swept)
  v1::ProfileShape profile = v1::PROFILE_SHAPE_TRAPEZOIDAL;
  v1::StageModel stage_request;  // the request's stage with the cell's motor and load
  absl::StatusOr<planner::StageModel> stage = absl::UnknownError("unresolved");
  // Its options and envelope, made once for all its strokes (with the stage).
  absl::StatusOr<PreparedPlan> prepared = absl::UnknownError("unresolved");
  PlanCall call;  // the goal's stroke set by each point in turn
};

// The cell of each point, made when a point's cell is not the previous
// point's: one per thread of a sweep, so its cell's request is that
// thread's to set strokes in.
class CellCursor {
 public:
  CellCursor(const std::function<SweepCell(size_t)>& make, size_t strokes_per_cell)
      : make_(make), strokes_per_cell_(strokes_per_cell) {}

  SweepCell& For(uint64_t index) {
    const size_t cell = index / strokes_per_cell_;
    if (!made_.has_value() || cell_ != cell) {
      made_ = make_(cell);
      cell_ = cell;
    }
    return *made_;
  }

 private:
  const std::function<SweepCell(size_t)>& make_;
  const size_t strokes_per_cell_;
  std::optional<SweepCell> made_;
  size_t cell_ = 0;
};

// Plans one point of `cell` at `stroke_m` (set in the cell's call).
//
// With `recommended` (executed points) the point carries the plan's
// recommendation, the settings Execute would run, instead of the plan's own.
v1::SweepPoint PlanPoint(SweepCell& cell, double stroke_m, uint64_t index, bool fixed_rate,
                         PlanDetail detail, bool recommended = false) {
  PlanCall& call = cell.call;
  call.detail = detail;
  v1::SweepPoint point;
  point.set_index(index);
  if (auto* g = std::get_if<FixedRateGoal>(&call.goal)) {
    g->stroke_m = stroke_m;
    point.set_profile(ProfileName(cell.profile));
  } else if (auto* g = std::get_if<MaxRateGoal>(&call.goal)) {
    g->stroke_m = stroke_m;
    point.set_profile("vendor_trapezoid");
  }
  // The resolved motor's name; an unresolved one is named by its index in
  // the request, never echoed (it can be long).
  point.set_motor(cell.stage.ok() ? cell.stage->motor.name
                                  : absl::StrCat("motors[", cell.motor_index, "]"));
  point.set_load_kg(cell.stage.ok() ? cell.stage->load_mass_kg : cell.load_kg);
  point.set_stroke_m(stroke_m);
  absl::StatusOr<PlanResult> result =
      !cell.stage.ok()      ? absl::StatusOr<PlanResult>(cell.stage.status())
      : !cell.prepared.ok() ? absl::StatusOr<PlanResult>(cell.prepared.status())
                            : RunPlan(*cell.stage, *cell.prepared, call);
  if (!result.ok()) {
    point.set_error(std::string(result.status().message()));
    return point;
  }
  FillSweepPoint(*result, fixed_rate, recommended, point);
  return point;
}

// Sends the points in index order: in batches of about `batch_bytes`, or
// one per event in the per-point form. A batch also goes out when kMaxWait
// has passed since the previous message (the first point goes out at once),
// or after every point when `flush_each`.
class SweepEmitter {
 public:
  SweepEmitter(const std::function<bool(const v1::SweepEvent&)>& send, uint64_t total, bool per_point,
               size_t batch_bytes, bool flush_each)
      : send_(send),
        total_(total),
        per_point_(per_point),
        batch_bytes_(batch_bytes),
        flush_each_(flush_each) {}

  // False once the stream is broken or cancelled.
  bool Add(v1::SweepPoint&& point) {
    ++done_;
    if (per_point_) {
      v1::SweepEvent event;
      *event.mutable_point() = std::move(point);
      return SendEvent(std::move(event));
    }
    bytes_ += point.ByteSizeLong();
    *batch_.add_points() = std::move(point);
    if (flush_each_ || bytes_ >= batch_bytes_ || Due()) return Flush();
    return true;
  }

  // Sends the batch if its time has come (between chunks: a slow chunk
  // must not hold the points before it past the wait).
  bool FlushIfDue() { return Due() ? Flush() : true; }

  bool Flush() {
    if (batch_.points_size() == 0) return true;
    v1::SweepEvent event = std::move(batch_);
    batch_ = v1::SweepEvent();
    bytes_ = 0;
    return SendEvent(std::move(event));
  }

 private:
  static constexpr std::chrono::milliseconds kMaxWait{50};

  // Nothing sent yet, or kMaxWait since the last message.
  bool Due() const {
    return !sent_any_ || std::chrono::steady_clock::now() - last_sent_ >= kMaxWait;
  }

  bool SendEvent(v1::SweepEvent event) {
    event.set_done(done_);
    event.set_total(total_);
    sent_any_ = true;
    last_sent_ = std::chrono::steady_clock::now();
    return send_(std::move(event));
  }

  const std::function<bool(const v1::SweepEvent&)>& send_;
  const uint64_t total_;
  const bool per_point_;
  const size_t batch_bytes_;
  const bool flush_each_;
  uint64_t done_ = 0;
  v1::SweepEvent batch_;
  size_t bytes_ = 0;
  bool sent_any_ = false;
  std::chrono::steady_clock::time_point last_sent_;
};

// Points per chunk of a plan-only sweep's parallel planning (about 0.1 to
// 10 ms of work), and chunks in flight per helper.
constexpr size_t kPointsPerChunk = 256;
constexpr size_t kChunksInFlightPerWorker = 4;

}  // namespace

grpc::Status RunSweep(ServiceContext& context, const v1::SweepRequest& request,
                      const StopSnapshot& stops_at_arrival,
                      const std::function<bool(const v1::SweepEvent&)>& send,
                      const std::atomic<int>& stop_cause) {
  const absl::StatusOr<std::vector<double>> strokes = Strokes(request);
  if (!strokes.ok()) return ToGrpcStatus(strokes.status());
  std::vector<std::string> motors(request.motors().begin(), request.motors().end());
  for (size_t i = 0; i < motors.size(); ++i) {
    if (motors[i].size() > kMaxNameBytes) {
      return ToGrpcStatus(base::InvalidField(
          absl::StrCat("motors[", i, "]"), absl::StrCat("'", motors[i], "'"),
          absl::StrCat(motors[i].size(), " bytes, more than a name's ", kMaxNameBytes)));
    }
  }
  if (motors.empty()) motors.push_back("");
  std::vector<double> loads(request.loads_kg().begin(), request.loads_kg().end());
  const bool use_stage_load = loads.empty();
  if (use_stage_load) loads.push_back(0.0);
  // 0 = max-rate points; anything else must be a rate.
  if (!(request.cycle_hz() == 0.0 ||
        (std::isfinite(request.cycle_hz()) && request.cycle_hz() > 0.0))) {
    return ToGrpcStatus(base::InvalidField("cycle_hz", request.cycle_hz(),
                                           "must be 0 (max-rate points) or a rate > 0 Hz"));
  }
  // 0 = the default of 3 cycles per executed point.
  if (request.cycles() < 0 || request.cycles() > 1000000) {
    return ToGrpcStatus(base::InvalidField("cycles", request.cycles(),
                                           "must be 0 (3 per point) or in [1, 1000000]"));
  }
  const bool fixed_rate = request.cycle_hz() > 0.0;
  std::vector<v1::ProfileShape> profiles;
  for (int shape : request.profiles()) profiles.push_back(static_cast<v1::ProfileShape>(shape));
  if (profiles.empty() || !fixed_rate) profiles.assign(1, v1::PROFILE_SHAPE_TRAPEZOIDAL);
  for (size_t i = 0; i < loads.size(); ++i) {
    if (!(std::isfinite(loads[i]) && loads[i] >= 0)) {
      return ToGrpcStatus(base::InvalidField(absl::StrCat("loads_kg[", i, "]"), loads[i],
                                             "must be finite and >= 0"));
    }
  }
  size_t batch_bytes = 65536;
  if (request.batch_bytes() != 0) {
    if (request.batch_bytes() < 1024 || request.batch_bytes() > 1048576) {
      return ToGrpcStatus(base::InvalidField("batch_bytes", request.batch_bytes(),
                                             "must be 0 (65536) or in [1024, 1048576]"));
    }
    batch_bytes = request.batch_bytes();
  }
  const uint64_t total = motors.size() * loads.size() * profiles.size() * strokes->size();
  if (total > static_cast<uint64_t>(kMaxSweepPoints)) {
    return ToGrpcStatus(absl::InvalidArgumentError(absl::StrCat(
        "sweep grid: ", total, " points, more than the bound of ", kMaxSweepPoints)));
  }
  if (request.execute() && fixed_rate) {
    return ToGrpcStatus(base::InvalidField(
        "execute", "executed sweeps run vendor moves; leave cycle_hz at 0 (max-rate points)"));
  }
  const AxisEntry* axis = nullptr;
  if (request.execute()) {
    absl::StatusOr<AxisEntry*> found = context.axes.Find(request.axis());
    if (!found.ok()) return ToGrpcStatus(found.status());
    axis = *found;
    // The load and the motor of an executed point are physical (on a
    // virtual axis: its configured plant). A point whose load or motor the
    // axis does not carry would measure another stage than it predicts.
    const double axis_load_kg = axis->stage.load_mass_kg;
    const auto carried = [&](double kg) { return std::fabs(kg - axis_load_kg) <= 1e-9; };
    const auto refuse_load = [&](const std::string& field, double kg) {
      return ToGrpcStatus(absl::FailedPreconditionError(absl::StrCat(
          field, " = ", kg, ": an executed sweep runs on the axis's own load (", axis_load_kg,
          " kg on '", axis->name, "'); the ", axis->backend,
          " axis cannot change it per point. Plan the load sweep without execute, or configure "
          "an axis with that load_kg")));
    };
    if (request.stage().has_load_kg() && !carried(request.stage().load_kg())) {
      return refuse_load("stage.load_kg", request.stage().load_kg());
    }
    for (size_t i = 0; i < loads.size() && !use_stage_load; ++i) {
      if (!carried(loads[i])) return refuse_load(absl::StrCat("loads_kg[", i, "]"), loads[i]);
    }
    for (size_t i = 0; i < motors.size(); ++i) {
      if (!motors[i].empty() && motors[i] != axis->stage.motor.name) {
        return ToGrpcStatus(absl::FailedPreconditionError(absl::StrCat(
            "motors[", i, "] = '", base::Quote(motors[i]), "': an executed sweep runs on the axis's own "
            "motor ('", axis->stage.motor.name, "' on '", axis->name,
            "'); plan the motor sweep without execute")));
      }
    }
  }
  const std::string default_stage = DefaultStageName(context);
  // Executed points plan over the axis's own stage (its configured load included).
  const auto resolve = [&](const v1::StageModel& wire) {
    return axis != nullptr ? ResolveStageOver(wire, context.catalog, axis->stage)
                           : ResolveStage(wire, context.catalog, default_stage);
  };
  // Check the options and the base stage once, so a bad request fails as a whole.
  if (absl::StatusOr<planner::StageModel> base = resolve(request.stage()); !base.ok()) {
    return ToGrpcStatus(base.status());
  }
  if (absl::Status s = ToServoOptions(request.options()).status(); !s.ok()) return ToGrpcStatus(s);
  if (absl::Status s = ToReportOptions(request.options()).status(); !s.ok()) {
    return ToGrpcStatus(s);
  }

  const PlanDetail detail =
      request.paper_columns_only() ? PlanDetail::kPaperOnly : PlanDetail::kReports;
  // Cell c of the grid (motors, loads, profiles in that order), made when a
  // point needs it: a chunk of points spans few cells, and no list of cells
  // grows with the grid.
  // [counts] The executing axis's tracking limit (0: plan-only, or not known).
  const double axis_tracking_limit =
      axis != nullptr ? axis->axis->Describe().tracking_limit_counts : 0.0;
  // The options of every cell: executed points keep their recommendation
  // clear of the axis's limit.
  v1::PlanOptions cell_options = request.options();
  if (axis_tracking_limit > 0.0 && !cell_options.has_tracking_limit_counts()) {
    cell_options.set_tracking_limit_counts(axis_tracking_limit);
  }
  const std::function<SweepCell(size_t)> make_cell = [&](size_t c) {
    SweepCell cell;
    cell.profile = profiles[c % profiles.size()];
    c /= profiles.size();
    cell.load_kg = loads[c % loads.size()];
    cell.motor_index = c / loads.size();
    cell.stage_request = request.stage();
    if (!motors[cell.motor_index].empty()) {
      cell.stage_request.mutable_motor()->set_catalog_name(motors[cell.motor_index]);
    }
    if (!use_stage_load) cell.stage_request.set_load_kg(cell.load_kg);
    cell.call.omit_trajectory = true;
    if (fixed_rate) {
      FixedRateGoal goal;
      goal.shape = ToShape(cell.profile);
      goal.cycle_hz = request.cycle_hz();
      // A fixed-rate sweep is the paper's "keep the time, give up stroke" curve.
      goal.allow_shorter_stroke = true;
      cell.call.goal = goal;
    } else {
      cell.call.goal = MaxRateGoal{};
    }
    cell.stage = resolve(cell.stage_request);
    if (cell.stage.ok()) cell.prepared = PrepareFromWire(*cell.stage, cell_options);
    return cell;
  };
  const size_t strokes_per_cell = strokes->size();
  SweepEmitter emitter(send, total, request.per_point_events(), batch_bytes, request.execute());
  const auto cancelled = [] { return grpc::Status(grpc::CANCELLED, "sweep cancelled"); };

  if (request.execute()) {
    // Executed points run one after another on the axis.
    CellCursor cells(make_cell, strokes_per_cell);
    for (uint64_t index = 0; index < total; ++index) {
      if (stop_cause.load() != 0) return cancelled();
      SweepCell& cell = cells.For(index);
      // The recommendation is what runs, as an Execute of the same plan would.
      v1::SweepPoint point = PlanPoint(
          cell, (*strokes)[index % strokes_per_cell], index, fixed_rate,
          detail == PlanDetail::kPaperOnly ? PlanDetail::kAnswer : PlanDetail::kFull,
          /*recommended=*/true);
      if (!point.error().empty()) {
        if (!emitter.Add(std::move(point))) return cancelled();
        continue;
      }
      ExecutionRequest run;
      run.axis = request.axis();
      run.settings = FromWire(point.vendor_settings());
      run.model = *cell.stage;  // the point's motor and load predict its rate
      run.cycles = request.cycles() > 0 ? request.cycles() : 3;
      run.stream_telemetry = false;
      run.settings_from = SettingsOrigin::kPlan;
      run.request_json = RunRecordJson(run, cell.stage_request);
      run.stops_at_arrival = stops_at_arrival;
      NullSink sink;
      absl::StatusOr<ExecutionSummary> summary = RunExecution(context, run, sink, stop_cause);
      point.set_executed(summary.ok());
      if (!summary.ok()) {
        point.set_error(std::string(summary.status().message()));
        if (!emitter.Add(std::move(point))) return cancelled();
        continue;
      }
      // The execution's own prediction: with the axis's drive timing (read
      // at its enable) and its calibration.
      point.set_predicted_cycle_hz(summary->predicted_cycle_hz);
      point.set_predicted_cycle_hz_low(summary->predicted_cycle_hz_low);
      point.set_predicted_cycle_hz_high(summary->predicted_cycle_hz_high);
      point.set_per_move_overhead_ms(summary->per_move_overhead_ms);
      point.set_measured_cycle_hz(summary->measured_cycle_hz);
      point.set_run_id(summary->run_id);
      if (summary->stop_reason != StopReason::kCompleted) {
        point.set_error(
            absl::StrCat("execution ended: ", wire::EnumLabel(ToWire(summary->stop_reason)), " ",
                         summary->detail));
        // A point that did not complete (an operator's Stop, a fault, an
        // e-stop, the disk) ends the sweep: the next point must not move
        // the axis again.
        emitter.Add(std::move(point));
        return ToGrpcStatus(StatusOfSummary(*summary));
      }
      if (!emitter.Add(std::move(point))) return cancelled();
    }
    return grpc::Status::OK;
  }

  // Plan-only: chunks of points planned on the request pool and this
  // thread, sent in index order; at most a few chunks per worker are held.
  RequestPool* pool = context.requests.get();
  const int helpers = pool != nullptr ? pool->threads() : 0;
  OrderedChunksOptions chunking;
  chunking.chunks = static_cast<size_t>((total + kPointsPerChunk - 1) / kPointsPerChunk);
  chunking.window = kChunksInFlightPerWorker * static_cast<size_t>(helpers + 1);
  chunking.helpers = helpers;
  bool stream_ok = true;
  RunOrderedChunks<std::vector<v1::SweepPoint>>(
      pool, chunking,
      [&](size_t chunk) {
        std::vector<v1::SweepPoint> points;
        const uint64_t first = chunk * kPointsPerChunk;
        const uint64_t end = std::min<uint64_t>(total, first + kPointsPerChunk);
        points.reserve(end - first);
        CellCursor cells(make_cell, strokes_per_cell);
        for (uint64_t index = first; index < end; ++index) {
          if (stop_cause.load() != 0) break;  // the consumer ends the sweep
          points.push_back(PlanPoint(cells.For(index), (*strokes)[index % strokes_per_cell], index,
                                     fixed_rate, detail));
        }
        return points;
      },
      [&](std::vector<v1::SweepPoint>&& points) {
        if (stop_cause.load() != 0) return stream_ok = false;
        for (v1::SweepPoint& point : points) {
          if (!emitter.Add(std::move(point))) return stream_ok = false;
        }
        return stream_ok = emitter.FlushIfDue();
      });
  if (!stream_ok || stop_cause.load() != 0) return cancelled();
  if (!emitter.Flush()) return cancelled();
  return grpc::Status::OK;
}

}  // namespace shuttle::server
