// A run's watch, from its record.
#include "shuttle/server/service/watch_run.h"

#include <algorithm>
#include <chrono>
#include <thread>
#include <vector>

#include "shuttle/base/field_error.h"
#include "shuttle/base/status_macros.h"
#include "shuttle/server/wire/conversion.h"

namespace shuttle::server {

absl::Status WatchRunRecord(RunStore& runs, const v1::WatchRunRequest& request,
                            const std::function<bool(const v1::WatchRunEvent&)>& send,
                            const std::atomic<int>& stop_cause) {
  if (request.from_cycle() < 0) {
    return base::InvalidField("from_cycle", request.from_cycle(), "must be >= 0 (0: the first)");
  }
  SHUTTLE_ASSIGN_OR_RETURN(v1::Run run, runs.GetRun(request.run_id()));
  v1::WatchRunEvent event;
  *event.mutable_run() = run;
  if (!send(event)) return absl::CancelledError("the watcher went away");
  int64_t next = std::max<int64_t>(1, request.from_cycle());
  bool ended = run.state() != v1::RUN_STATE_RUNNING;
  while (true) {
    if (stop_cause.load() != 0) return absl::CancelledError("the watch was cancelled");
    SHUTTLE_ASSIGN_OR_RETURN(const std::vector<CycleCompleted> rows,
                             runs.ListCycles(request.run_id(), next, kDefaultCyclePage));
    for (const CycleCompleted& row : rows) {
      event.Clear();
      *event.mutable_cycle() = ToWire(row);
      if (!send(event)) return absl::CancelledError("the watcher went away");
      next = row.cycle + 1;
    }
    if (!rows.empty()) continue;
    // Every row is on disk before the run is closed: once it reads ended,
    // one more read has them all.
    if (ended) break;
    SHUTTLE_ASSIGN_OR_RETURN(run, runs.GetRun(request.run_id()));
    ended = run.state() != v1::RUN_STATE_RUNNING;
    if (!ended) {
      std::this_thread::sleep_for(std::chrono::duration<double>(kWatchPollS));
    }
  }
  event.Clear();
  *event.mutable_summary() = run.summary();
  if (!send(event)) return absl::CancelledError("the watcher went away");
  return absl::OkStatus();
}

}  // namespace shuttle::server
