// What every RPC handler shares: the catalogue, the axes, the run records,
// and the bounded resources request work runs on.
#pragma once

#include <atomic>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "shuttle/server/motion/axis_registry.h"
#include "shuttle/server/config/catalog.h"
#include "shuttle/server/metrics/server_metrics.h"
#include "shuttle/server/motion/idempotency_keys.h"
#include "shuttle/server/records/calibration_record.h"
#include "shuttle/server/records/record_writer.h"
#include "shuttle/server/service/request_pool.h"
#include "shuttle/server/records/run_store.h"
#include "shuttle/server/service/stream_slots.h"

namespace shuttle::server {

class DetachedRuns;  // motion/detached_runs.h

// Identify requests that may wait for the one Identify thread.
inline constexpr int kMaxQueuedIdentify = 8;

struct ServiceContext {
  Catalog catalog;
  AxisRegistry axes;
  std::unique_ptr<RunStore> runs;
  // Writes each motion's telemetry and close off the motion's thread.
  std::unique_ptr<RecordWriter> records;
  // Compute work (Plan, a plan-only sweep's helpers), apart from gRPC's
  // threads.
  std::unique_ptr<RequestPool> requests;
  // Work on the run database (GetRun, ListRuns, Calibrate,
  // ListCalibrations): a disk that stalls fills this pool, not the other.
  std::unique_ptr<RequestPool> record_requests;
  std::unique_ptr<StreamSlots> streams = std::make_unique<StreamSlots>(32, 8);
  // Identify, one at a time (each holds its run's telemetry and the fit's
  // arrays, README "Limits"); the next ones wait in its queue.
  std::unique_ptr<RequestPool> identify_requests;
  size_t stream_buffer_bytes = 1 << 20;  // [bytes] per stream
  std::atomic<bool> shutting_down{false};  // set first on SIGTERM: motions stop
  IdempotencyKeys idempotency_keys;
  // Each axis's latest saved calibration (nullopt: it has none), read from
  // the run store at start-up and kept by every save, so DescribeStage and
  // Execute read no SQLite.
  std::mutex calibrations_mutex;
  std::map<std::string, std::optional<CalibrationRecord>> latest_calibrations;
  // What Prometheus scrapes (metrics/): counted whether or not it is served.
  std::shared_ptr<ServerMetrics> metrics = std::make_shared<ServerMetrics>();
  // The runs the server owns (a detached Execute's); unset: none are taken.
  // Last, so that it goes first: its runs use everything above.
  std::shared_ptr<DetachedRuns> detached;
};

// The stage name plans use when a request names none: the first axis's.
inline std::string DefaultStageName(const ServiceContext& context) {
  const std::vector<AxisEntry*> axes = context.axes.All();
  return axes.empty() ? std::string("reference") : axes.front()->stage.name;
}

}  // namespace shuttle::server
