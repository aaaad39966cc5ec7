// What each shuttlectl command does against one target: call the RPC through
// the call layer and turn the outcome into a TargetResult (JSON, a Table,
// an exit code and notes) that the report aggregates over targets.
#pragma once

#include <grpcpp/support/status.h>

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "cli/calls.h"
#include "cli/progress.h"
#include "cli/table.h"
#include "shuttle/v1/motion.grpc.pb.h"

namespace shuttle::cli {

class SweepRowWriter;

// The outcome of one command on one target.
struct TargetResult {
  std::string target;
  grpc::Status status;             // the call's (OK when it succeeded)
  int exit_code = 0;               // ExitCode for this target alone
  std::string json;                // the result as JSON; empty: none
  Table table;                     // the result for text and CSV; empty: none
  bool record = false;             // the table is one record (text: "column value" lines)
  std::vector<std::string> notes;  // lines for stderr: warnings, early stops
  bool streamed = false;           // the output was written while the call ran
};

// Where a streaming command reports progress: `progress` may be null;
// `slot` is this target's slot in it; `label` prefixes info lines.
struct ProgressSlot {
  Progress* progress = nullptr;
  size_t slot = 0;
  std::string label;
};

// plan: the plan's summary row (the recommendation; all of it with
// `details`), or its sampled trajectory when `trajectory`.
TargetResult RunPlan(v1::Motion::StubInterface* stub, const v1::PlanRequest& request,
                     bool trajectory, const CallOptions& options, bool details = true);

struct ExecuteOptions {
  // After Ctrl-C, how long to poll GetRun for the run's summary [s].
  double summary_wait_s = 10.0;
  // Sees every event as it arrives (before RunExecute handles it); may be empty.
  std::function<void(const v1::ExecuteEvent&)> on_event;
};

// execute: streams the run; the result is its ExecuteSummary. After Ctrl-C
// the summary is fetched with GetRun (the server stops the axis first).
TargetResult RunExecute(v1::Motion::StubInterface* stub, const v1::ExecuteRequest& request,
                        const CallOptions& options, const ProgressSlot& progress,
                        const ExecuteOptions& execute_options = {});

// sweep: one row per point, in index order; the points received before a
// failure are kept. With `rows`, each point is written there as it arrives
// and the result holds none (`streamed`); otherwise the result holds them all.
TargetResult RunSweep(v1::Motion::StubInterface* stub, const v1::SweepRequest& request,
                      const CallOptions& options, const ProgressSlot& progress,
                      SweepRowWriter* rows = nullptr);

TargetResult RunDescribe(v1::Motion::StubInterface* stub, const v1::DescribeStageRequest& request,
                         const CallOptions& options);

TargetResult RunStop(v1::Motion::StubInterface* stub, const v1::StopRequest& request,
                     const CallOptions& options);

TargetResult RunListRuns(v1::Motion::StubInterface* stub, const v1::ListRunsRequest& request,
                         const CallOptions& options);

// runs get: the run's row, or its telemetry samples when the request asks for them.
TargetResult RunGetRun(v1::Motion::StubInterface* stub, const v1::GetRunRequest& request,
                       const CallOptions& options);

TargetResult RunIdentify(v1::Motion::StubInterface* stub, const v1::IdentifyRequest& request,
                         const CallOptions& options);

TargetResult RunCalibrate(v1::Motion::StubInterface* stub, const v1::CalibrateRequest& request,
                          const CallOptions& options);
TargetResult RunListCalibrations(v1::Motion::StubInterface* stub,
                                 const v1::ListCalibrationsRequest& request,
                                 const CallOptions& options);

}  // namespace shuttle::cli
