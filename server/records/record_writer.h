// Writes motions' run records off the motion's thread. Telemetry batches and
// each run's close go through one bounded queue to one writer thread, so a
// slow, stalled or full disk never holds a moving axis: a motion learns of
// a full queue or a failed write at its next Append, and then stops.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "absl/status/status.h"
#include "absl/time/time.h"
#include "shuttle/server/records/run_store.h"
#include "shuttle/hal/axis_sample.h"
#include "shuttle/server/motion/execution_types.h"

namespace shuttle::server {

class RecordWriter {
 public:
  // What has become of one run's record.
  class Recording {
   public:
    explicit Recording(std::string run_id) : run_id_(std::move(run_id)) {}
    const std::string& run_id() const { return run_id_; }
    // Samples on disk so far (the record's count: the ones its policy kept).
    int64_t stored_samples() const;
    // The run's stream, in samples, through which every sample the policy
    // kept is on disk: a stream shows no sample past it.
    int64_t stored_stream() const;
    // Cycle rows on disk so far.
    int64_t stored_cycles() const;
    // The first failed write of this run (telemetry or close); OK if none.
    absl::Status error() const;
    // Waits up to `max_wait` until the stream is stored through sample
    // `stream_samples` (or a write failed); true if it is.
    bool WaitStored(int64_t stream_samples, absl::Duration max_wait) const;

   private:
    friend class RecordWriter;
    const std::string run_id_;
    mutable std::mutex mutex_;
    std::condition_variable closed_cv_;
    mutable std::condition_variable stored_cv_;
    int64_t stored_samples_ = 0;
    int64_t stored_stream_ = 0;
    int64_t stored_cycles_ = 0;
    absl::Status error_;
    bool write_failed_ = false;  // nothing more of the run is written
    // Stream samples from here on were refused or cut: nothing from there is written.
    int64_t first_refused_ = INT64_MAX;
    std::optional<absl::Status> closed_;  // the close's outcome, once written or failed
  };

  // `max_queued_batches`: telemetry batches that may wait for the disk;
  // `max_lag`: the longest one may wait unwritten, however few wait.
  RecordWriter(RunStore& store, size_t max_queued_batches,
               absl::Duration max_lag = absl::Seconds(2));
  ~RecordWriter();  // writes what is queued, then joins
  RecordWriter(const RecordWriter&) = delete;
  RecordWriter& operator=(const RecordWriter&) = delete;

  // A run's recording; a resumed one's goes on after `stored_samples` and
  // `stored_cycles` already on disk.
  std::shared_ptr<Recording> Begin(const std::string& run_id, int64_t stored_samples = 0,
                                   int64_t stored_cycles = 0);

  // Queues the record's part of the stream's samples [stream_first,
  // stream_end): the `batch` its policy keeps, numbered in the record from
  // `first_index`, and the rows of the cycles they closed (in one
  // transaction; a part with neither only moves stored_stream), waiting up to
  // `wait_for_room` while the queue is full or its oldest batch has waited
  // `max_lag`. Not OK, with nothing queued, when an earlier write of this
  // run failed (that error) or there is still no room (UNAVAILABLE): the
  // motion must then stop. So a motion runs unrecorded for at most about
  // `max_lag`, whatever the queue's size.
  struct StreamSpan {
    int64_t first = 0;  // the stream's first sample in this part
    int64_t end = 0;    // one past its last
  };
  absl::Status Append(const std::shared_ptr<Recording>& recording, int64_t first_index,
                      std::vector<hal::AxisSample> batch, std::vector<CycleCompleted> cycles,
                      StreamSpan stream, absl::Duration wait_for_room = absl::ZeroDuration());

  // Queues the run's close after its batches (the summary's
  // telemetry_samples becomes the stored count, the cycle rows the stored ones; the run's state follows its
  // stop reason; the writer's thread puts it in the record's wire form) and waits up to `wait` for
  // it. Returns the close's outcome, or DEADLINE_EXCEEDED while it still
  // waits: the record is then cut at the samples stored by then (the
  // batches still queued are dropped), so the count the caller reports is
  // the count the record will hold. A close that fails is retried in the
  // background for about a minute, so a disk that comes back still gets
  // the record closed.
  absl::Status Close(const std::shared_ptr<Recording>& recording, ExecutionSummary summary,
                     absl::Duration wait);

  // Telemetry batches queued or being written, now (no lock: for metrics).
  int64_t queued_batches() const { return queued_batches_now_.load(); }
  // Writes that failed so far: telemetry parts and closes (each attempt).
  uint64_t write_errors() const { return write_errors_.load(); }

 private:
  struct Item {
    std::shared_ptr<Recording> recording;
    int64_t first_index = 0;             // in the record
    StreamSpan stream;                   // the stream's samples it accounts for
    std::vector<hal::AxisSample> batch;  // stored column by column
    std::vector<CycleCompleted> cycles;  // a row each
    bool close = false;
    ExecutionSummary summary;
    int attempts = 0;
    std::chrono::steady_clock::time_point retry_at;  // a failed close's next attempt
  };
  void Work();
  void Write(Item& item);

  // True when a batch may be queued: room in the queue, and none waiting
  // since `max_lag_`. Holds mutex_.
  bool HasRoom(std::chrono::steady_clock::time_point now) const;

  RunStore& store_;
  const size_t max_queued_batches_;
  const std::chrono::steady_clock::duration max_lag_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::condition_variable room_;  // a batch left the queue
  std::deque<Item> queue_;
  size_t queued_batches_ = 0;  // queued or being written
  // When each of those batches was queued, oldest first (written in order).
  std::deque<std::chrono::steady_clock::time_point> batch_times_;
  std::deque<Item> retries_;  // closes that failed, retried once a second (at most 64 wait)
  bool stopping_ = false;
  std::atomic<int64_t> queued_batches_now_{0};  // queued_batches_, readable without mutex_
  std::atomic<uint64_t> write_errors_{0};
  std::thread worker_;
};

}  // namespace shuttle::server
