// The record policy's schedule, its size estimate and its ring.
#include "shuttle/server/motion/record_policy.h"

#include <algorithm>
#include <cmath>

#include "shuttle/base/field_error.h"

namespace shuttle::server {
namespace {

// The schedule's stride for cycle `cycle` past the full-rate ones: every
// 10th cycle in (100, 1000], every 100th in (1000, 10000], ...
int64_t Stride(int64_t cycle) {
  int64_t stride = 1;
  for (int64_t hi = 1000; cycle > hi / 10; hi *= 10) stride = hi / 100;
  return stride;
}

}  // namespace

absl::Status ValidateRecordPolicy(const RecordPolicy& policy) {
  if (policy.full_rate_cycles < 1 || policy.full_rate_cycles > 1000000) {
    return base::InvalidField("record.full_rate_cycles", policy.full_rate_cycles,
                              "must be in [1, 1000000] cycles (0: the default, 100)");
  }
  if (!(policy.event_window_s >= 0.1 && policy.event_window_s <= 60.0)) {
    return base::InvalidField("record.event_window_s", policy.event_window_s,
                              "must be in [0.1, 60] s (0: the default, 2 s)");
  }
  return absl::OkStatus();
}

bool KeepsCycle(const RecordPolicy& policy, int64_t cycle) {
  if (policy.keep_all_telemetry || cycle <= policy.full_rate_cycles) return true;
  return cycle % Stride(cycle) == 0;
}

int64_t KeptCycles(const RecordPolicy& policy, int64_t cycles) {
  if (cycles <= 0) return 0;
  if (policy.keep_all_telemetry) return cycles;
  int64_t kept = std::min(cycles, policy.full_rate_cycles);
  // Decade by decade: cycles in (lo, hi] share one stride.
  for (int64_t lo = 0, hi = 100; lo < cycles; lo = hi, hi *= 10) {
    const int64_t from = std::max(lo, policy.full_rate_cycles) + 1;
    const int64_t to = std::min(hi, cycles);
    if (from > to) continue;
    const int64_t stride = std::max<int64_t>(hi / 100, 1);
    kept += to / stride - (from - 1) / stride;
  }
  return kept;
}

double EstimateRecordBytes(const RecordPolicy& policy, int64_t cycles, double samples_per_cycle,
                           double sample_hz) {
  const double all_samples = static_cast<double>(cycles) * samples_per_cycle;
  const double windows =
      kEstimatedEvents * 2.0 * policy.event_window_s * sample_hz;  // [samples]
  const double kept_samples = std::min(
      all_samples, static_cast<double>(KeptCycles(policy, cycles)) * samples_per_cycle + windows);
  return static_cast<double>(cycles) * kCycleRowBytes + kept_samples * kSampleBytes;
}

double HoursOfRecording(const RecordPolicy& policy, double free_bytes, double cycle_hz,
                        double sample_hz) {
  if (!(cycle_hz > 0.0) || !(sample_hz > 0.0) || !(free_bytes > 0.0)) return 0.0;
  const double samples_per_cycle = sample_hz / cycle_hz;
  // The most cycles that fit: the estimate grows with the cycles.
  int64_t fits = 0;
  int64_t too_many = 1;
  while (EstimateRecordBytes(policy, too_many, samples_per_cycle, sample_hz) <= free_bytes &&
         too_many < (int64_t{1} << 50)) {
    fits = too_many;
    too_many *= 2;
  }
  while (too_many - fits > 1) {
    const int64_t mid = fits + (too_many - fits) / 2;
    (EstimateRecordBytes(policy, mid, samples_per_cycle, sample_hz) <= free_bytes ? fits
                                                                                   : too_many) =
        mid;
  }
  return static_cast<double>(fits) / cycle_hz / 3600.0;
}

TelemetryKeeper::TelemetryKeeper(const RecordPolicy& policy, double sample_hz)
    : policy_(policy),
      ring_capacity_(static_cast<size_t>(std::ceil(policy.event_window_s * sample_hz))),
      window_samples_(static_cast<int64_t>(std::ceil(policy.event_window_s * sample_hz))) {}

void TelemetryKeeper::MarkEvent(std::vector<hal::AxisSample>& kept) {
  ++events_;
  for (const Waiting& w : ring_) kept.push_back(w.sample);
  ring_.clear();
  keep_after_event_ = window_samples_;
}

void TelemetryKeeper::Add(const hal::AxisSample& sample, int64_t index, int64_t cycle,
                          std::vector<hal::AxisSample>& kept) {
  // A fault's alert rising is an event; torque saturation is a warning
  // that a lagging axis raises every cycle, so it is not.
  const uint32_t alerts = sample.alerts & ~static_cast<uint32_t>(hal::kAlertTorqueSaturated);
  if ((alerts & ~last_alerts_) != 0) MarkEvent(kept);
  last_alerts_ = alerts;
  next_index_ = index + 1;
  const bool keep = keep_after_event_ > 0 || KeepsCycle(policy_, cycle);
  if (keep_after_event_ > 0) --keep_after_event_;
  // Nothing older waits: it goes to the record now, in order.
  if (keep && ring_.empty()) {
    kept.push_back(sample);
    return;
  }
  ring_.push_back(Waiting{sample, index, keep});
  while (ring_.size() > ring_capacity_) {
    if (ring_.front().keep) kept.push_back(ring_.front().sample);
    ring_.pop_front();
  }
}

}  // namespace shuttle::server
