// Which raw telemetry a run's record keeps, and what a record costs on disk.
//
// Every cycle keeps its row (CycleCompleted, tens of bytes). Raw samples are
// kept for the first `full_rate_cycles` cycles, then on a logarithmic
// schedule (about 90 cycles a decade: every 10th cycle to 1,000, every
// 100th to 10,000, every 1,000th to 100,000, ...), and within
// `event_window_s` before and after every event (an alert rising, a limit
// crossed, a stop, the motion's end; not torque saturation, a warning) from
// an in-memory ring that the kept samples pass through. So a run's
// raw telemetry grows with the logarithm of its cycles and its size is the
// cycle rows': 10^6 cycles at 4 cm and 2 Hz is about 110 MB.
#pragma once

#include <cstdint>
#include <deque>
#include <vector>

#include "absl/status/status.h"
#include "shuttle/hal/axis_sample.h"

namespace shuttle::server {

struct RecordPolicy {
  bool keep_all_telemetry = false;   // every sample of every cycle
  int64_t full_rate_cycles = 100;    // [cycles] kept whole from the first, in [1, 10^6]
  double event_window_s = 2.0;       // [s] kept before and after an event, in [0.1, 60]
};

inline constexpr int64_t kDefaultFullRateCycles = 100;
inline constexpr double kDefaultEventWindowS = 2.0;  // [s]

// INVALID_ARGUMENT naming "record.<field>" and its value.
absl::Status ValidateRecordPolicy(const RecordPolicy& policy);

// Whether the schedule keeps the raw samples of `cycle` (1-based; the
// samples before the first cycle's crossing count as cycle 1).
bool KeepsCycle(const RecordPolicy& policy, int64_t cycle);
// How many of cycles 1..`cycles` the schedule keeps whole.
int64_t KeptCycles(const RecordPolicy& policy, int64_t cycles);

// [bytes] What a row and a raw sample take in the record (SQLite pages,
// keys and indexes included), as measured on the reference run
// (tests/integration/long_run_test.cc checks these against a real file).
inline constexpr double kCycleRowBytes = 90.0;
inline constexpr double kSampleBytes = 100.0;
// [Hz] The rate free disk is shown as hours of (DescribeStage): the
// reference case's.
inline constexpr double kReferenceCycleHz = 2.0;
// [events] The stops, alerts and limits a run's estimate allows windows for.
inline constexpr int kEstimatedEvents = 4;

// [bytes] The record of a run of `cycles` cycles of `samples_per_cycle`
// samples each at `sample_hz` [Hz] under `policy`: rows, the kept cycles'
// samples, and the windows of kEstimatedEvents events.
double EstimateRecordBytes(const RecordPolicy& policy, int64_t cycles, double samples_per_cycle,
                           double sample_hz);

// [h] The hours of motion at `cycle_hz` [Hz] and `sample_hz` [Hz] whose
// record fits in `free_bytes` under `policy` (what a disk holds, as
// recording time left).
double HoursOfRecording(const RecordPolicy& policy, double free_bytes, double cycle_hz,
                        double sample_hz);

// Applies a policy to a motion's samples as they stream: says which the
// record keeps, in time order. Past the cycles it keeps whole, the samples
// wait in a ring of the last `event_window_s`, each marked kept by the
// schedule or not; one leaving the ring is kept if marked, and an event
// keeps the whole ring (the window before it) and every sample of the next
// event_window_s. So the record lags the stream by up to event_window_s
// there, and a run's end (an event) always has its full window before it.
class TelemetryKeeper {
 public:
  // `sample_hz` [Hz]: the rate of the samples fed.
  TelemetryKeeper(const RecordPolicy& policy, double sample_hz);

  // Feeds the next sample, number `index` of the stream, of cycle `cycle`
  // (1-based); appends to `kept` what the record keeps now. A fault's alert
  // bit that rises in it is an event (torque saturation, a warning, is not).
  void Add(const hal::AxisSample& sample, int64_t index, int64_t cycle,
           std::vector<hal::AxisSample>& kept);
  // An event at the latest sample: the ring (the window before it) goes to
  // `kept`, and every sample of the next event_window_s is kept.
  void MarkEvent(std::vector<hal::AxisSample>& kept);

  // The stream's samples before this index are decided: the kept ones are
  // in what Add and MarkEvent returned.
  int64_t decided_through() const { return ring_.empty() ? next_index_ : ring_.front().index; }
  int64_t events() const { return events_; }

 private:
  struct Waiting {
    hal::AxisSample sample;
    int64_t index = 0;
    bool keep = false;  // the schedule keeps it
  };
  const RecordPolicy policy_;
  const size_t ring_capacity_;     // [samples] event_window_s at sample_hz
  const int64_t window_samples_;   // [samples] kept after an event
  std::deque<Waiting> ring_;
  int64_t next_index_ = 0;
  int64_t keep_after_event_ = 0;   // samples still to keep after the last event
  uint32_t last_alerts_ = 0;
  int64_t events_ = 0;
};

}  // namespace shuttle::server
