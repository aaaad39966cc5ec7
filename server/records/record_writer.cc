// The run-record writer thread.
#include "shuttle/server/records/record_writer.h"

#include <algorithm>
#include <utility>

#include "absl/strings/str_cat.h"
#include "shuttle/server/wire/conversion.h"
#include "spdlog/spdlog.h"

namespace shuttle::server {
namespace {

constexpr int kMaxCloseAttempts = 60;
constexpr size_t kMaxPendingCloses = 64;
constexpr auto kCloseRetryPeriod = std::chrono::seconds(1);

}  // namespace

int64_t RecordWriter::Recording::stored_samples() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return stored_samples_;
}

int64_t RecordWriter::Recording::stored_cycles() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return stored_cycles_;
}

int64_t RecordWriter::Recording::stored_stream() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return stored_stream_;
}

absl::Status RecordWriter::Recording::error() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return error_;
}

bool RecordWriter::Recording::WaitStored(int64_t stream_samples, absl::Duration max_wait) const {
  std::unique_lock<std::mutex> lock(mutex_);
  stored_cv_.wait_for(lock, absl::ToChronoNanoseconds(max_wait), [&] {
    return stored_stream_ >= stream_samples || write_failed_ || first_refused_ != INT64_MAX;
  });
  return stored_stream_ >= stream_samples;
}


RecordWriter::RecordWriter(RunStore& store, size_t max_queued_batches, absl::Duration max_lag)
    : store_(store),
      max_queued_batches_(max_queued_batches),
      max_lag_(std::chrono::duration_cast<std::chrono::steady_clock::duration>(
          absl::ToChronoNanoseconds(max_lag))),
      worker_([this] { Work(); }) {}

bool RecordWriter::HasRoom(std::chrono::steady_clock::time_point now) const {
  return queued_batches_ < max_queued_batches_ &&
         (batch_times_.empty() || now - batch_times_.front() < max_lag_);
}

RecordWriter::~RecordWriter() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  worker_.join();
}

std::shared_ptr<RecordWriter::Recording> RecordWriter::Begin(const std::string& run_id,
                                                             int64_t stored_samples,
                                                             int64_t stored_cycles) {
  auto recording = std::make_shared<Recording>(run_id);
  recording->stored_samples_ = stored_samples;
  recording->stored_cycles_ = stored_cycles;
  return recording;
}

absl::Status RecordWriter::Append(const std::shared_ptr<Recording>& recording, int64_t first_index,
                                  std::vector<hal::AxisSample> batch,
                                  std::vector<CycleCompleted> cycles, StreamSpan stream,
                                  absl::Duration wait_for_room) {
  if (absl::Status failed = recording->error(); !failed.ok()) return failed;
  {
    std::unique_lock<std::mutex> lock(mutex_);
    room_.wait_for(lock, absl::ToChronoNanoseconds(wait_for_room),
                   [this] { return HasRoom(std::chrono::steady_clock::now()); });
    const auto now = std::chrono::steady_clock::now();
    if (!HasRoom(now)) {
      const double waited_s =
          batch_times_.empty() ? 0.0
                               : std::chrono::duration<double>(now - batch_times_.front()).count();
      const absl::Status behind = absl::UnavailableError(
          queued_batches_ >= max_queued_batches_
              ? absl::StrCat("run store: the disk has fallen behind (", queued_batches_,
                             " telemetry batches wait to be written, limits.record_queue_batches)")
              : absl::StrCat("run store: the disk has fallen behind (a telemetry batch has "
                             "waited ", absl::SixDigits(waited_s),
                             " s to be written, limits.record_max_lag_ms)"));
      // The record now has a gap: what is queued before it is still
      // written, nothing after it, so the stored count is of a record
      // without holes.
      std::lock_guard<std::mutex> record_lock(recording->mutex_);
      if (recording->error_.ok()) recording->error_ = behind;
      recording->first_refused_ = std::min(recording->first_refused_, stream.first);
      recording->stored_cv_.notify_all();
      return behind;
    }
    Item item;
    item.recording = recording;
    item.first_index = first_index;
    item.stream = stream;
    item.batch = std::move(batch);
    item.cycles = std::move(cycles);
    queue_.push_back(std::move(item));
    ++queued_batches_;
    queued_batches_now_.store(static_cast<int64_t>(queued_batches_));
    batch_times_.push_back(now);
  }
  wake_.notify_one();
  return absl::OkStatus();
}

absl::Status RecordWriter::Close(const std::shared_ptr<Recording>& recording,
                                 ExecutionSummary summary, absl::Duration wait) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    Item item;
    item.recording = recording;
    item.close = true;
    item.summary = std::move(summary);
    queue_.push_back(std::move(item));  // a close is never refused: it is small and once per run
  }
  wake_.notify_one();
  std::unique_lock<std::mutex> lock(recording->mutex_);
  recording->closed_cv_.wait_for(lock, absl::ToChronoNanoseconds(wait),
                                 [&] { return recording->closed_.has_value(); });
  if (!recording->closed_.has_value()) {
    // Cut the record at what is stored now: the batches still queued are
    // not written, and the close, once the disk takes it, leaves exactly
    // this count, so the summary given now and the record agree.
    recording->first_refused_ = std::min(recording->first_refused_, recording->stored_stream_);
    return absl::DeadlineExceededError(absl::StrCat(
        "run store: closing run ", recording->run_id(), " still waits for the disk after ",
        absl::FormatDuration(wait)));
  }
  return *recording->closed_;
}

void RecordWriter::Write(Item& item) {
  Recording& r = *item.recording;
  if (!item.close) {
    {
      std::lock_guard<std::mutex> lock(r.mutex_);
      if (r.write_failed_ || item.stream.first >= r.first_refused_) return;  // past a gap
    }
    // A part the policy kept nothing of, closing no cycle, needs no disk.
    absl::Status written = item.batch.empty() && item.cycles.empty()
                               ? absl::OkStatus()
                               : store_.AppendTelemetry(r.run_id(), item.first_index, item.batch,
                                                        item.cycles);
    std::lock_guard<std::mutex> lock(r.mutex_);
    if (written.ok()) {
      // A batch the record was cut before while it was being written does
      // not count (the close removes its rows).
      if (item.stream.first < r.first_refused_) {
        r.stored_samples_ = item.first_index + static_cast<int64_t>(item.batch.size());
        r.stored_stream_ = std::max(r.stored_stream_, item.stream.end);
        if (!item.cycles.empty()) r.stored_cycles_ = item.cycles.back().cycle;
      }
    } else {
      write_errors_.fetch_add(1);
      r.write_failed_ = true;
      if (r.error_.ok()) {
        spdlog::error("run {}: telemetry not recorded, the motion stops: {}", r.run_id(),
                      std::string(written.message()));
        r.error_ = written;
      }
    }
    r.stored_cv_.notify_all();
    return;
  }
  item.summary.telemetry_samples = r.stored_samples();
  absl::Status closed = store_.FinishRun(r.run_id(), RunStateOf(item.summary.stop_reason),
                                         ToWire(item.summary), item.summary.telemetry_samples,
                                         r.stored_cycles());
  ++item.attempts;
  if (!closed.ok()) {
    write_errors_.fetch_add(1);
    spdlog::error("run {}: closing the record failed (attempt {} of {}): {}", r.run_id(),
                  item.attempts, kMaxCloseAttempts, std::string(closed.message()));
    if (item.attempts < kMaxCloseAttempts) {
      item.retry_at = std::chrono::steady_clock::now() + kCloseRetryPeriod;
      std::lock_guard<std::mutex> lock(mutex_);
      if (retries_.size() >= kMaxPendingCloses) {
        spdlog::error("run {}: given up closing its record ({} closes wait)",
                      retries_.front().recording->run_id(), retries_.size());
        retries_.pop_front();
      }
      retries_.push_back(item);
    }
  } else if (item.attempts > 1) {
    spdlog::info("run {}: record closed at attempt {}", r.run_id(), item.attempts);
  }
  std::lock_guard<std::mutex> lock(r.mutex_);
  if (!r.closed_.has_value()) {
    r.closed_ = closed;
    if (!closed.ok() && r.error_.ok()) r.error_ = closed;
  }
  r.closed_cv_.notify_all();
}

void RecordWriter::Work() {
  auto free_read_at = std::chrono::steady_clock::time_point{};
  while (true) {
    // The disk's figures, for whoever asks without touching the disk.
    if (const auto now = std::chrono::steady_clock::now(); now - free_read_at >= kCloseRetryPeriod) {
      store_.RefreshDiskFigures();
      free_read_at = now;
    }
    Item item;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      const auto retry_due = [this] {
        return !retries_.empty() && retries_.front().retry_at <= std::chrono::steady_clock::now();
      };
      wake_.wait_for(lock, kCloseRetryPeriod,
                     [&] { return stopping_ || !queue_.empty() || retry_due(); });
      if (retry_due()) {  // due retries go first: a busy queue never starves them
        item = std::move(retries_.front());
        retries_.pop_front();
      } else if (!queue_.empty()) {
        item = std::move(queue_.front());
        queue_.pop_front();
      } else if (stopping_) {
        return;  // retries left are given up: the next start marks them interrupted
      } else {
        continue;
      }
    }
    Write(item);
    if (!item.close) {
      // Counted until written: a batch being written still holds the disk's attention.
      std::lock_guard<std::mutex> lock(mutex_);
      --queued_batches_;
      queued_batches_now_.store(static_cast<int64_t>(queued_batches_));
      batch_times_.pop_front();
      room_.notify_all();
    }
  }
}

}  // namespace shuttle::server
