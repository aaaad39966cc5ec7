// shuttlectl sweep: rate against stroke over a grid, a row per point.
#include <algorithm>
#include <optional>

#include "absl/strings/str_cat.h"
#include "cli/app.h"
#include "cli/exit_codes.h"
#include "cli/format.h"
#include "cli/verbs/verbs.h"

namespace shuttle::cli {
namespace {

class SweepVerb final : public Verb {
 public:
  void Define(CLI::App& app) override {
    command_ = app.add_subcommand(
        "sweep", "rate against stroke over strokes, loads, motors (and profiles at --rate)");
    AddStageFlags(command_, &flags_.stage);
    AddOptionFlags(command_, &flags_.options);
    command_
        ->add_option("--strokes", flags_.strokes,
                     UnitHelp("start:stop:step or a,b,c, e.g. 1.5cm:10cm:0.5cm", Quantity::kLength))
        ->required();
    command_->add_option("--loads", flags_.loads,
                         UnitHelp("a,b,c or start:stop:step, e.g. 0,40lb,80lb", Quantity::kMass));
    command_->add_option("--motors", flags_.motors, "comma-separated catalogue motors");
    command_->add_option("--profiles", flags_.profiles, "comma-separated profiles (with --rate)");
    command_->add_flag("--allow-shorter-stroke", flags_.allow_shorter_stroke,
                       "with --rate: keep the rate on a shorter stroke where the motor cannot "
                       "keep it (the paper's curve; requested_stroke_m and stroke_shortfall_m "
                       "say by how much) instead of refusing the point as plan does");
    command_->add_option("--rate", flags_.rate,
                         UnitHelp("fixed-rate sweep at this cycle rate", Quantity::kRate));
    command_->add_flag("--execute", flags_.execute, "run each point on the axis");
    command_->add_option("--cycles", flags_.cycles, "cycles per executed point");
    command_->add_option("--axis", flags_.axis, "axis for --execute");
    command_->add_flag("--paper-columns-only", flags_.paper_columns_only,
                       "leave out the time-optimal, feasible-settings, thermal and energy "
                       "columns (faster for large grids)");
    command_->add_flag("--per-point-events", flags_.per_point_events,
                       "ask for one point per stream message instead of batches (slower; the "
                       "baseline of shuttle-sweep-bench)");
    command_
        ->add_option("--batch-bytes", flags_.batch_bytes,
                     "bytes of points per stream message, [1024, 1048576]; default 65536")
        ->check(CLI::Range(1024u, 1048576u));
  }
  bool Chosen() const override { return command_->parsed(); }
  bool Streaming() const override { return true; }
  // A sweep of one target streams its rows to stdout as they come.
  bool StreamsRows(size_t targets) const override { return targets == 1; }

  absl::StatusOr<TargetCall> Prepare(const VerbContext& context) override {
    absl::StatusOr<v1::SweepRequest> request = BuildSweepRequest(flags_);
    if (!request.ok()) return request.status();
    // One target: rows go out as they arrive. Several: they are held, to
    // be merged into one table with a target column.
    if (context.targets.size() == 1) {
      rows_.emplace(context.format, SweepColumnsFor(*request), context.env.out);
    }
    return TargetCall([this, &context, request = *request](v1::Motion::StubInterface* stub,
                                                           size_t slot) {
      return RunSweep(stub, request, context.options,
                      context.Output(slot, Label(slot, context.targets)),
                      rows_.has_value() ? &*rows_ : nullptr);
    });
  }

 private:
  CLI::App* command_ = nullptr;
  SweepFlags flags_;
  std::optional<SweepRowWriter> rows_;
};

}  // namespace

TargetResult RunSweep(v1::Motion::StubInterface* stub, const v1::SweepRequest& request,
                      const CallOptions& options, const TargetOutput& output,
                      SweepRowWriter* rows) {
  TargetResult result;
  result.streamed = rows != nullptr;
  std::vector<v1::SweepPoint> points;  // held only without `rows`
  uint64_t received = 0, failed = 0, total = 0;
  const auto take = [&](const v1::SweepPoint& point) {
    ++received;
    if (!point.error().empty()) ++failed;
    if (rows != nullptr) {
      rows->Write(point);
    } else {
      points.push_back(point);
    }
  };
  result.status = CallSweep(stub, request, options, [&](const v1::SweepEvent& event) {
    // A batch (the default) or one point per event (per_point_events).
    for (const v1::SweepPoint& point : event.points()) take(point);
    if (event.has_point()) take(event.point());
    total = event.total();
    if (output.progress != nullptr) {
      output.progress->Update(output.slot, event.done(), event.total());
    }
  });
  SetExitFromStatus(options, &result);
  if (rows != nullptr) {
    rows->Finish(result.status.ok());
  } else if (result.status.ok() || !points.empty()) {
    // The server sends in index order; a sort keeps the table's promise anyway.
    std::stable_sort(
        points.begin(), points.end(),
        [](const v1::SweepPoint& a, const v1::SweepPoint& b) { return a.index() < b.index(); });
    if (output.format == OutputFormat::kJson) {
      result.json = MessageJsonArray(points);
    } else {
      result.table = SweepTable(points, SweepColumnsFor(request));
    }
  }
  if (!result.status.ok() && received > 0) {
    result.notes.push_back(
        absl::StrCat("sweep stopped after ", received, " of ", total, " points"));
  }
  if (failed > 0) {
    result.notes.push_back(
        absl::StrCat(failed, " of ", received, " points failed (see the error column)"));
    if (result.exit_code == kExitOk) result.exit_code = kExitPointsFailed;
  }
  return result;
}

std::unique_ptr<Verb> MakeSweepVerb() { return std::make_unique<SweepVerb>(); }

}  // namespace shuttle::cli
