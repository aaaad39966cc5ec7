// Run records in SQLite: a run is written before motion starts, its
// telemetry appended batch by batch, and closed after motion ends, so a
// crash leaves an "interrupted" record, never a hole.
#pragma once

#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <functional>

#include "absl/status/statusor.h"
#include "shuttle/planner/identification.h"
#include "shuttle/v1/calibrate.pb.h"
#include "shuttle/v1/runs.pb.h"

struct sqlite3;

namespace shuttle::server {

class RunStore {
 public:
  // Opens (creating if needed) the database at `path` and marks every run
  // left "running" by an earlier process as "interrupted".
  static absl::StatusOr<std::unique_ptr<RunStore>> Open(const std::string& path);
  ~RunStore();
  RunStore(const RunStore&) = delete;
  RunStore& operator=(const RunStore&) = delete;

  // Records a new running run. With a non-empty idempotency key already
  // used, returns ALREADY_EXISTS and writes nothing.
  absl::Status CreateRun(const std::string& run_id, const std::string& axis,
                         const std::string& request_json, const std::string& idempotency_key);
  // The run id recorded under an idempotency key, if any.
  std::optional<std::string> RunForKey(const std::string& idempotency_key);
  // Appends telemetry samples (durable when this returns).
  absl::Status AppendTelemetry(const std::string& run_id, int64_t first_index,
                               const std::vector<v1::TelemetrySample>& samples);
  // Closes a run with its final state and summary.
  absl::Status FinishRun(const std::string& run_id, v1::RunState state,
                         const v1::ExecuteSummary& summary);
  absl::StatusOr<v1::Run> GetRun(const std::string& run_id, bool include_telemetry);
  // Newest first; `state` UNSPECIFIED lists every state.
  absl::StatusOr<std::vector<v1::Run>> ListRuns(int limit, v1::RunState state);
  // The run's telemetry as the fit needs it (time, torque, velocity: 24
  // bytes a sample, not a message each), at most `max_samples`; CANCELLED
  // as soon as `cancelled()` says so (asked every few thousand rows).
  absl::StatusOr<planner::Telemetry> ReadFitTelemetry(const std::string& run_id,
                                                      int64_t max_samples,
                                                      const std::function<bool()>& cancelled);
  // Saves a calibration (its created_at is set here) and returns it.
  absl::StatusOr<v1::Calibration> SaveCalibration(v1::Calibration calibration);
  // The calibrations of `axis` (empty: every axis), newest first, at most `limit`.
  absl::StatusOr<std::vector<v1::Calibration>> ListCalibrations(const std::string& axis, int limit);
  // PRAGMA integrity_check: "ok" when the file is sound.
  absl::StatusOr<std::string> IntegrityCheck();

 private:
  explicit RunStore(sqlite3* db) : db_(db) {}
  absl::Status Exec(const char* sql);

  // Writes go through db_; reads through their own connection (WAL lets
  // them run beside a write), so no read, however long, holds up the
  // telemetry of a moving axis.
  std::mutex mutex_;  // db_
  sqlite3* db_;
  std::mutex read_mutex_;  // read_db_
  sqlite3* read_db_ = nullptr;
};

// A ListRuns filter's check: UNSPECIFIED (all) or a RunState value
// (INVALID_ARGUMENT naming `state` otherwise).
absl::Status ValidateRunStateFilter(int state);

// How a run state is stored (the runs table's text column, as earlier
// versions wrote it), and back; text no version wrote reads as UNSPECIFIED.
const char* RunStateText(v1::RunState state);
v1::RunState RunStateFromText(absl::string_view text);

// A new random run id (32 hex digits).
std::string NewRunId();

}  // namespace shuttle::server
