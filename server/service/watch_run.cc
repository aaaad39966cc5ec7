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
  if (!(request.telemetry_hz() >= 0.0 && request.telemetry_hz() <= kMaxWatchTelemetryHz)) {
    return base::InvalidField("telemetry_hz", request.telemetry_hz(),
                              absl::StrCat("must be 0 (none) or in (0, ", kMaxWatchTelemetryHz,
                                           "] Hz"));
  }
  SHUTTLE_ASSIGN_OR_RETURN(v1::Run run, runs.GetRun(request.run_id()));
  // Telemetry from the attach on, thinned by time to the asked rate.
  const double spacing_s = request.telemetry_hz() > 0.0 ? 1.0 / request.telemetry_hz() : 0.0;
  int64_t next_sample = run.telemetry_samples();
  double last_sent_s = -1e300;
  const auto send_telemetry = [&]() -> absl::StatusOr<bool> {
    if (spacing_s <= 0.0) return true;
    while (true) {
      SHUTTLE_ASSIGN_OR_RETURN(const v1::Run page,
                               runs.GetRun(request.run_id(), TelemetryPage{next_sample, kWatchPage}));
      if (page.telemetry_size() == 0) return true;
      v1::WatchRunEvent batch;
      v1::TelemetryBatch& out = *batch.mutable_telemetry();
      for (int i = 0; i < page.telemetry_size(); ++i) {
        const v1::TelemetrySample& sample = page.telemetry(i);
        // A segment's clock starts again at 0: a step back is a new start.
        if (sample.time_s() < last_sent_s) last_sent_s = -1e300;
        if (sample.time_s() - last_sent_s + 1e-9 < spacing_s) continue;
        if (out.samples_size() == 0) out.set_first_index(static_cast<uint64_t>(next_sample + i));
        *out.add_samples() = sample;
        last_sent_s = sample.time_s();
      }
      next_sample = page.telemetry_next_index();
      if (out.samples_size() > 0 && !send(batch)) return false;
      if (page.telemetry_size() < kWatchPage) return true;
    }
  };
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
    SHUTTLE_ASSIGN_OR_RETURN(const bool still_there, send_telemetry());
    if (!still_there) return absl::CancelledError("the watcher went away");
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
