// The per-target command runners.
#include "cli/commands.h"

#include <algorithm>
#include <chrono>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "cli/exit_codes.h"
#include "cli/format.h"
#include "cli/sweep_writer.h"
#include "shuttle/wire/enum_label.h"

namespace shuttle::cli {
namespace {

bool CancelledByUser(const CallOptions& options, const grpc::Status& status) {
  return options.cancel != nullptr && options.cancel->cancelled() &&
         status.error_code() == grpc::StatusCode::CANCELLED;
}

// Sets the exit code of a finished call from its status (and the user's Ctrl-C).
void SetExitFromStatus(const CallOptions& options, TargetResult* result) {
  if (CancelledByUser(options, result->status)) {
    result->exit_code = kExitInterrupted;
  } else {
    result->exit_code = ExitCodeForStatus(result->status);
  }
}

void Log(const ProgressSlot& progress, const std::string& line) {
  if (progress.progress != nullptr) progress.progress->Log(absl::StrCat(progress.label, line));
}

// After a cancelled Execute: polls GetRun until the run is no longer running
// and returns its summary, if it has one within `wait_s`.
std::optional<v1::ExecuteSummary> FetchSummaryAfterCancel(v1::Motion::StubInterface* stub,
                                                          const std::string& run_id, double wait_s,
                                                          const std::string& token) {
  const auto until = std::chrono::steady_clock::now() +
                     std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                         std::chrono::duration<double>(wait_s));
  CallOptions options;  // not registered: the user's Ctrl-C must not cancel this one
  options.token = token;
  options.deadline = std::chrono::duration<double>(2.0);
  v1::GetRunRequest request;
  request.set_run_id(run_id);
  while (true) {
    v1::Run run;
    const grpc::Status status = CallGetRun(stub, request, options, &run);
    if (status.ok() && run.state() != v1::RUN_STATE_RUNNING && run.has_summary())
      return run.summary();
    if (std::chrono::steady_clock::now() >= until) return std::nullopt;
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
}

template <typename Response, typename Call, typename ToTable>
TargetResult Unary(const CallOptions& options, bool record, Call call, ToTable to_table) {
  TargetResult result;
  result.record = record;
  Response response;
  result.status = call(&response);
  SetExitFromStatus(options, &result);
  if (result.status.ok()) {
    result.json = MessageJson(response);
    result.table = to_table(response);
  }
  return result;
}

}  // namespace

TargetResult RunPlan(v1::Motion::StubInterface* stub, const v1::PlanRequest& request,
                     bool trajectory, const CallOptions& options, bool details) {
  TargetResult result = Unary<v1::PlanResponse>(
      options, !trajectory,
      [&](v1::PlanResponse* r) { return CallPlan(stub, request, options, r); },
      [&](const v1::PlanResponse& r) {
        return trajectory ? TrajectoryTable(r) : PlanTable(r, details);
      });
  return result;
}

TargetResult RunExecute(v1::Motion::StubInterface* stub, const v1::ExecuteRequest& request,
                        const CallOptions& options, const ProgressSlot& progress,
                        const ExecuteOptions& execute_options) {
  TargetResult result;
  result.record = true;
  std::optional<v1::Accepted> accepted;
  std::optional<v1::ExecuteSummary> summary;
  const uint64_t cycles = static_cast<uint64_t>(std::max(0, request.cycles()));
  result.status = CallExecute(stub, request, options, [&](const v1::ExecuteEvent& event) {
    if (execute_options.on_event) execute_options.on_event(event);
    switch (event.event_case()) {
      case v1::ExecuteEvent::kAccepted:
        accepted = event.accepted();
        Log(progress, absl::StrFormat("run %s %s on axis %s: predicted %.4g Hz", accepted->run_id(),
                                      accepted->replayed() ? "replayed" : "accepted",
                                      accepted->axis(), accepted->predicted_cycle_hz()));
        if (progress.progress != nullptr) progress.progress->Update(progress.slot, 0, cycles);
        break;
      case v1::ExecuteEvent::kCycle:
        if (progress.progress != nullptr) {
          progress.progress->Update(progress.slot, static_cast<uint64_t>(event.cycle().cycle()),
                                    cycles);
        }
        break;
      case v1::ExecuteEvent::kSummary:
        summary = event.summary();
        break;
      default:
        break;
    }
  });
  SetExitFromStatus(options, &result);
  if (result.exit_code == kExitInterrupted && !summary.has_value() && accepted.has_value() &&
      !accepted->run_id().empty()) {
    summary = FetchSummaryAfterCancel(stub, accepted->run_id(), execute_options.summary_wait_s,
                                      options.token);
    result.notes.push_back(summary.has_value()
                               ? absl::StrCat("interrupted: run ", accepted->run_id(), " ended '",
                                              wire::EnumLabel(summary->stop_reason()), "' after ",
                                              summary->completed_cycles(), " cycles")
                               : absl::StrCat("interrupted: no summary of run ", accepted->run_id(),
                                              " yet; see `shuttlectl runs get ", accepted->run_id(),
                                              "`"));
  }
  if (result.exit_code == kExitInterrupted && !accepted.has_value()) {
    result.notes.push_back(
        "interrupted before the server accepted the run; had it started, the server stopped it "
        "(see `shuttlectl runs list`)");
  }
  if (summary.has_value()) {
    result.json = MessageJson(*summary);
    result.table = ExecuteSummaryTable(*summary);
    if (result.exit_code == kExitOk && summary->stop_reason() != v1::STOP_REASON_COMPLETED) {
      result.exit_code = kExitRunIncomplete;
      result.notes.push_back(absl::StrCat(
          "run ", summary->run_id(), " stopped early: ", wire::EnumLabel(summary->stop_reason()),
          summary->detail().empty() ? "" : " (", summary->detail(),
          summary->detail().empty() ? "" : ")"));
    }
  } else if (result.exit_code == kExitOk) {
    result.exit_code = kExitInternal;
    result.notes.push_back("the Execute stream ended without a summary");
  }
  return result;
}

TargetResult RunSweep(v1::Motion::StubInterface* stub, const v1::SweepRequest& request,
                      const CallOptions& options, const ProgressSlot& progress,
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
    if (progress.progress != nullptr) {
      progress.progress->Update(progress.slot, event.done(), event.total());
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
    result.json = MessageJsonArray(points);
    result.table = SweepTable(points, SweepColumnsFor(request));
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

TargetResult RunDescribe(v1::Motion::StubInterface* stub, const v1::DescribeStageRequest& request,
                         const CallOptions& options) {
  return Unary<v1::StageDescription>(
      options, true,
      [&](v1::StageDescription* r) { return CallDescribeStage(stub, request, options, r); },
      [](const v1::StageDescription& r) { return StageTable(r); });
}

TargetResult RunStop(v1::Motion::StubInterface* stub, const v1::StopRequest& request,
                     const CallOptions& options) {
  return Unary<v1::StopResponse>(
      options, true, [&](v1::StopResponse* r) { return CallStop(stub, request, options, r); },
      [](const v1::StopResponse& r) { return StopTable(r); });
}

TargetResult RunListRuns(v1::Motion::StubInterface* stub, const v1::ListRunsRequest& request,
                         const CallOptions& options) {
  return Unary<v1::ListRunsResponse>(
      options, false,
      [&](v1::ListRunsResponse* r) { return CallListRuns(stub, request, options, r); },
      [](const v1::ListRunsResponse& r) {
        return RunsTable(std::vector<v1::Run>(r.runs().begin(), r.runs().end()));
      });
}

TargetResult RunGetRun(v1::Motion::StubInterface* stub, const v1::GetRunRequest& request,
                       const CallOptions& options) {
  return Unary<v1::Run>(
      options, !request.include_telemetry(),
      [&](v1::Run* r) { return CallGetRun(stub, request, options, r); },
      [&](const v1::Run& r) {
        return request.include_telemetry() ? TelemetryTable(r) : RunsTable({r});
      });
}

TargetResult RunIdentify(v1::Motion::StubInterface* stub, const v1::IdentifyRequest& request,
                         const CallOptions& options) {
  TargetResult result = Unary<v1::IdentifyResponse>(
      options, true,
      [&](v1::IdentifyResponse* r) { return CallIdentify(stub, request, options, r); },
      [](const v1::IdentifyResponse& r) { return IdentifyTable(r); });
  return result;
}

TargetResult RunCalibrate(v1::Motion::StubInterface* stub, const v1::CalibrateRequest& request,
                          const CallOptions& options) {
  return Unary<v1::CalibrateResponse>(
      options, true,
      [&](v1::CalibrateResponse* r) { return CallCalibrate(stub, request, options, r); },
      [](const v1::CalibrateResponse& r) { return CalibrateTable(r); });
}

TargetResult RunListCalibrations(v1::Motion::StubInterface* stub,
                                 const v1::ListCalibrationsRequest& request,
                                 const CallOptions& options) {
  return Unary<v1::ListCalibrationsResponse>(
      options, false,
      [&](v1::ListCalibrationsResponse* r) {
        return CallListCalibrations(stub, request, options, r);
      },
      [](const v1::ListCalibrationsResponse& r) { return CalibrationsTable(r); });
}

}  // namespace shuttle::cli
