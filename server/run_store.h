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

#include "absl/status/statusor.h"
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
  absl::Status FinishRun(const std::string& run_id, const std::string& state,
                         const v1::ExecuteSummary& summary);
  absl::StatusOr<v1::Run> GetRun(const std::string& run_id, bool include_telemetry);
  absl::StatusOr<std::vector<v1::Run>> ListRuns(int limit, const std::string& state);
  // PRAGMA integrity_check: "ok" when the file is sound.
  absl::StatusOr<std::string> IntegrityCheck();

 private:
  explicit RunStore(sqlite3* db) : db_(db) {}
  absl::Status Exec(const char* sql);

  std::mutex mutex_;
  sqlite3* db_;
};

// A new random run id (32 hex digits).
std::string NewRunId();

}  // namespace shuttle::server
