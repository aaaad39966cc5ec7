// The limits a run stops on (limit detection), checked on the server as
// each cycle closes: what a wear test watches when no one watches it.
#pragma once

#include <cstdint>
#include <deque>
#include <functional>
#include <optional>
#include <string>

#include "absl/status/status.h"
#include "shuttle/server/motion/execution_types.h"

namespace shuttle::server {

// 0 in a field: not checked.
struct StopConditions {
  double max_duration_s = 0.0;         // [s] of motion, at most kMaxRunDurationS
  double rate_drift_fraction = 0.0;    // [-] of the baseline rate, in (0, 1)
  int64_t drift_baseline_cycles = 100; // [cycles] in [1, 100000]
  double max_following_error_m = 0.0;  // [m] a cycle's max |commanded - measured|
  double max_peak_torque_n_m = 0.0;    // [N m] a cycle's largest |torque|
  // [s] Consecutive cycles whose RMS torque is above the rated torque at
  // their RMS speed, for this long.
  double rms_over_rated_s = 0.0;
};

// [N m] The motor's rated (continuous) torque at a platform speed [m/s].
using RatedTorqueAt = std::function<double(double speed_m_s)>;

inline constexpr double kMaxRunDurationS = 365.0 * 24 * 3600;  // [s]
inline constexpr int64_t kDefaultDriftBaselineCycles = 100;

// INVALID_ARGUMENT naming "stop_if.<field>" and its value: negative or NaN
// limits, a duration past the bound, a drift finer than the rate's
// resolution (one sample period of `sample_hz` [Hz] over the period
// predicted at `predicted_cycle_hz` [Hz]) or a baseline out of range.
// `has_rated_curve`: the axis's motor has one (rms_over_rated_s needs it).
absl::Status ValidateStopConditions(const StopConditions& conditions, double sample_hz,
                                    double predicted_cycle_hz, bool has_rated_curve = true);

// Watches one motion's cycles against its conditions.
class StopConditionWatch {
 public:
  explicit StopConditionWatch(const StopConditions& conditions, RatedTorqueAt rated = {})
      : conditions_(conditions), rated_(std::move(rated)) {}

  // The first limit the closed cycle `row` crosses, if any (rows come in
  // order; a row closed by the motion's end, period 0, has no rate).
  std::optional<LimitCrossed> Check(const CycleCompleted& row);
  // The duration limit at motion time `motion_time_s` [s], in cycle `cycle`.
  std::optional<LimitCrossed> CheckDuration(double motion_time_s, int64_t cycle) const;

 private:
  const StopConditions conditions_;
  const RatedTorqueAt rated_;
  double over_rated_s_ = 0.0;      // [s] of consecutive cycles over the rated torque
  int64_t baseline_periods_ = 0;   // closed periods in the baseline so far
  double baseline_sum_s_ = 0.0;    // [s] their sum
  std::deque<double> recent_s_;    // [s] the last drift_baseline_cycles periods
  double recent_sum_s_ = 0.0;      // [s] their sum
};

// "rate_drift_fraction: ..." and the like: what the limit was and where it crossed.
std::string DescribeLimit(const LimitCrossed& limit);

}  // namespace shuttle::server
