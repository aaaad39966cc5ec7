// Run records in SQLite: a run is written before motion starts, its
// telemetry appended batch by batch, and closed after motion ends, so a
// crash leaves an "interrupted" record, never a hole.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <functional>

#include "absl/status/statusor.h"
#include "shuttle/hal/axis_sample.h"
#include "shuttle/server/motion/execution_types.h"
#include "shuttle/server/records/calibration_record.h"
#include "shuttle/planner/identification.h"
#include "shuttle/v1/calibrate.pb.h"
#include "shuttle/v1/runs.pb.h"

struct sqlite3;

namespace shuttle::server {

// [samples] The largest page of telemetry GetRun returns (about 2.5 MB on
// the wire, under a client's default 4 MB limit; a few MB in memory).
inline constexpr int kMaxTelemetryPage = 50000;
// [rows] The largest page of cycle rows ListCycles returns (about 3.3 MB on
// the wire, under a client's default 4 MB limit), and the default one.
inline constexpr int kMaxCyclePage = 40000;
inline constexpr int kDefaultCyclePage = 10000;
// [cycles] The closed cycles the recent measured rate is over.
inline constexpr int kRecentCycles = 100;

// A run as a motion reads it back (a replay of its idempotency key), in
// core types.
struct RecordedRun {
  enum class State { kRunning, kInterrupted, kEnded };
  std::string axis;
  std::string request_json;
  State state = State::kEnded;
  ExecutionSummary summary;       // as stored (its run_id and axis set)
  int64_t telemetry_samples = 0;  // stored in the record
  int64_t completed_cycles = 0;   // cycle rows on disk
  double motion_s = 0.0;          // [s] of motion: its closed cycles' periods on disk
};

// A page of a run's telemetry: samples [start_index, start_index + size).
struct TelemetryPage {
  int64_t start_index = 0;
  int size = kMaxTelemetryPage;
};

// Where a page of a list resumes: after the row with this key (newest
// first), from a page token the wire layer made (page_token.h).
struct ListCursor {
  std::string created_at;  // RFC 3339 as stored (runs only)
  int64_t row = 0;         // the row's rowid (runs) or id (calibrations)
};

// ListRuns' filters and page: newest first (created_at, then insertion).
struct RunQuery {
  int page_size = 50;             // in [1, 1000]
  v1::RunState state = v1::RUN_STATE_UNSPECIFIED;  // UNSPECIFIED: every state
  std::string axis;               // empty: every axis
  std::string created_after;      // RFC 3339 as stored, inclusive; empty: no bound
  std::string created_before;     // exclusive; empty: no bound
  std::optional<ListCursor> after;  // unset: the first page
};

template <typename Row>
struct ListPage {
  std::vector<Row> rows;
  std::optional<ListCursor> next;  // set when more rows follow
};

class RunStore {
 public:
  // Opens (creating if needed) the database at `path` and marks every run
  // left "running" by an earlier process as "interrupted".
  static absl::StatusOr<std::unique_ptr<RunStore>> Open(const std::string& path);
  ~RunStore();
  RunStore(const RunStore&) = delete;
  RunStore& operator=(const RunStore&) = delete;

  // Records a new running run with what is known of it before it moves
  // (`accepted`: its prediction, settings and requested cycles). With a
  // non-empty idempotency key already used, returns ALREADY_EXISTS and
  // writes nothing; a disk that cannot take it is UNAVAILABLE.
  absl::Status CreateRun(const std::string& run_id, const std::string& axis,
                         const std::string& request_json, const std::string& idempotency_key,
                         const v1::ExecuteSummary& accepted = {});
  // The same with the motion core's summary, stored in its wire form.
  absl::Status CreateRun(const std::string& run_id, const std::string& axis,
                         const std::string& request_json, const std::string& idempotency_key,
                         const ExecutionSummary& accepted);
  // Marks an interrupted run running again and opens its next segment
  // (from the cycle after its last row); returns the segment's number.
  // FAILED_PRECONDITION for a run that is not interrupted (or moves in this
  // process).
  absl::StatusOr<int> ResumeRun(const std::string& run_id);
  // The run id recorded under an idempotency key, if any.
  std::optional<std::string> RunForKey(const std::string& idempotency_key);
  // Appends telemetry samples, each field straight into its column, and
  // the rows of the cycles they closed, in one transaction (durable when
  // this returns); the run's live progress (cycles done, their periods)
  // moves with them.
  absl::Status AppendTelemetry(const std::string& run_id, int64_t first_index,
                               const std::vector<hal::AxisSample>& samples,
                               const std::vector<CycleCompleted>& cycles = {});
  // Closes a run with its final state and summary. With `samples_kept`
  // (`cycles_kept`), the record then holds exactly that many samples
  // (cycle rows): any past them, written after the record was cut, are
  // removed.
  absl::Status FinishRun(const std::string& run_id, v1::RunState state,
                         const v1::ExecuteSummary& summary,
                         std::optional<int64_t> samples_kept = std::nullopt,
                         std::optional<int64_t> cycles_kept = std::nullopt);
  // The run's cycle rows from `first_cycle` (1-based), at most `limit`, in
  // order; NOT_FOUND for an unknown run.
  absl::StatusOr<std::vector<CycleCompleted>> ListCycles(const std::string& run_id,
                                                         int64_t first_cycle, int limit);
  // The run; with `page`, also that page of its samples (and
  // telemetry_next_index).
  absl::StatusOr<v1::Run> GetRun(const std::string& run_id,
                                 std::optional<TelemetryPage> page = std::nullopt);
  // The run in core types, without telemetry.
  absl::StatusOr<RecordedRun> GetRecordedRun(const std::string& run_id);
  // Newest first; `state` UNSPECIFIED lists every state.
  absl::StatusOr<std::vector<v1::Run>> ListRuns(int limit, v1::RunState state);
  // A page of the runs `query` filters, newest first. Keyset paging: a run
  // recorded after the first page was read never shifts a later page (no
  // run twice, none skipped).
  absl::StatusOr<ListPage<v1::Run>> ListRunPage(const RunQuery& query);
  // A page of the calibrations of `axis` (empty: every axis), newest first.
  absl::StatusOr<ListPage<CalibrationRecord>> ListCalibrationPage(
      const std::string& axis, int page_size, const std::optional<ListCursor>& after);
  // The run's telemetry as the fit needs it (time, torque, velocity: 24
  // bytes a sample, not a message each), at most `max_samples`; CANCELLED
  // as soon as `cancelled()` says so (asked every few thousand rows).
  absl::StatusOr<planner::Telemetry> ReadFitTelemetry(const std::string& run_id,
                                                      int64_t max_samples,
                                                      const std::function<bool()>& cancelled);
  // Saves a calibration (its created_at is set here) and returns it; the
  // axis keeps its newest `keep_per_axis`, the older ones are removed.
  absl::StatusOr<v1::Calibration> SaveCalibration(v1::Calibration calibration,
                                                  int keep_per_axis = 100);
  // The same in core types, stored in its wire form.
  absl::StatusOr<CalibrationRecord> SaveCalibrationRecord(const CalibrationRecord& calibration,
                                                          int keep_per_axis = 100);
  // The calibrations of `axis` (empty: every axis), newest first, at most
  // `limit`: the first page of ListCalibrationPage.
  absl::StatusOr<std::vector<CalibrationRecord>> ListCalibrationRecords(const std::string& axis,
                                                                        int limit);
  // PRAGMA integrity_check: "ok" when the file is sound.
  absl::StatusOr<std::string> IntegrityCheck();
  // What Open could not write (marking earlier runs interrupted on a full
  // disk), empty when all went well.
  const std::string& open_warning() const { return open_warning_; }
  // Runs an earlier process left moving, marked interrupted by Open.
  int interrupted_at_open() const { return interrupted_at_open_; }
  // The directory the database file is in: its disk's free space decides
  // whether a run may start.
  const std::string& directory() const { return directory_; }
  // [bytes] Free to an unprivileged writer on that disk (and kept as the
  // last known figure).
  absl::StatusOr<uint64_t> FreeBytes() const;
  // Reads the disk figures below again: FreeBytes, the file sizes and the
  // pages written. The writer's thread calls it every second or so (it
  // asks the writing connection, which that thread uses anyway).
  void RefreshDiskFigures() const;
  // [bytes] The figure FreeBytes last read, with no call to the disk.
  uint64_t LastFreeBytes() const { return last_free_bytes_.load(); }
  // [bytes] The database file and its WAL, as RefreshDiskFigures last read them.
  uint64_t LastFileBytes() const { return last_file_bytes_.load(); }
  // [bytes] Pages the writing connection has written (SQLite's cache
  // writes, WAL frames included, times the page size), as
  // RefreshDiskFigures last read them.
  uint64_t WrittenBytes() const { return written_bytes_.load(); }

 private:
  explicit RunStore(sqlite3* db) : db_(db) {}
  absl::Status Exec(const char* sql);
  // The latest cycle row, the recent rate and the time left, from the
  // cycles table (read_db_, read_mutex_ held).
  void FillProgress(int64_t run_rowid, v1::Run& run);
  // Its segments, each with its first and last cycle (read_mutex_ held).
  void FillSegments(int64_t run_rowid, v1::Run& run);
  std::set<std::string> Active();

  // Writes go through db_; reads through their own connection (WAL lets
  // them run beside a write), so no read, however long, holds up the
  // telemetry of a moving axis.
  std::mutex mutex_;  // db_
  sqlite3* db_;
  std::mutex read_mutex_;  // read_db_
  sqlite3* read_db_ = nullptr;
  std::string open_warning_;
  int interrupted_at_open_ = 0;
  std::string directory_;
  std::string path_;
  int lock_fd_ = -1;  // path_.lock, flocked while the store is open
  int64_t page_size_bytes_ = 4096;  // [bytes] read at Open
  mutable std::atomic<uint64_t> last_free_bytes_{0};
  mutable std::atomic<uint64_t> last_file_bytes_{0};
  mutable std::atomic<uint64_t> written_bytes_{0};
  // Runs this process created and has not finished: a "running" record not
  // among them was left by an earlier process.
  std::mutex active_mutex_;
  std::set<std::string> active_;
};

// A ListRuns filter's check: UNSPECIFIED (all) or a RunState value
// (INVALID_ARGUMENT naming `state` otherwise).
absl::Status ValidateRunStateFilter(int state);

// How a run state is stored (the runs table's text column, as earlier
// versions wrote it), and back; text no version wrote reads as UNSPECIFIED.
const char* RunStateText(v1::RunState state);
v1::RunState RunStateFromText(absl::string_view text);

// A new random run id: 32 hex digits of 128 bits from the OS (getrandom).
std::string NewRunId();

}  // namespace shuttle::server
