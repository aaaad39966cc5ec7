// WatchRun: a run's rows as they reach its record, then its summary. Read
// from the record, so a watcher resumes from any cycle and misses none,
// and a slow one only reads more slowly: it never touches the motion.
#pragma once

#include <atomic>
#include <functional>

#include "absl/status/status.h"
#include "shuttle/server/records/run_store.h"
#include "shuttle/v1/runs.pb.h"

namespace shuttle::server {

// [s] How often a running run's record is read again for new rows.
inline constexpr double kWatchPollS = 0.1;
// [Hz] The most telemetry a watcher may ask for; [samples] a telemetry read.
inline constexpr double kMaxWatchTelemetryHz = 100000.0;
inline constexpr int kWatchPage = 10000;

// Sends the run, its rows from request.from_cycle, and once it has ended
// its summary, through `send` (false: the stream is gone; the watch then
// ends). NOT_FOUND for an unknown run, INVALID_ARGUMENT for a negative
// from_cycle, CANCELLED once `stop_cause` is set.
absl::Status WatchRunRecord(RunStore& runs, const v1::WatchRunRequest& request,
                            const std::function<bool(const v1::WatchRunEvent&)>& send,
                            const std::atomic<int>& stop_cause);

}  // namespace shuttle::server
