// Limit detection, cycle by cycle.
#include "shuttle/server/motion/stop_conditions.h"

#include <cmath>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "shuttle/base/field_error.h"

namespace shuttle::server {
namespace {

// OK when `value` is 0 (not checked) or a positive finite number.
absl::Status OffOrPositive(const char* field, double value, const char* unit) {
  if (value == 0.0 || (std::isfinite(value) && value > 0.0)) return absl::OkStatus();
  return base::InvalidField(absl::StrCat("stop_if.", field), value,
                            absl::StrCat("must be 0 (not checked) or a positive ", unit));
}

}  // namespace

absl::Status ValidateStopConditions(const StopConditions& c, double sample_hz,
                                    double predicted_cycle_hz, bool has_rated_curve) {
  if (absl::Status s = OffOrPositive("rms_over_rated_s", c.rms_over_rated_s, "number of seconds");
      !s.ok()) {
    return s;
  }
  if (c.rms_over_rated_s > kMaxRunDurationS) {
    return base::InvalidField("stop_if.rms_over_rated_s", c.rms_over_rated_s,
                              absl::StrCat("must be at most ", kMaxRunDurationS, " s (365 days)"));
  }
  if (c.rms_over_rated_s > 0.0 && !has_rated_curve) {
    return base::InvalidField("stop_if.rms_over_rated_s", c.rms_over_rated_s,
                              "needs the motor's rated curve, and the axis's motor has none");
  }
  if (absl::Status s = OffOrPositive("max_duration_s", c.max_duration_s, "number of seconds");
      !s.ok()) {
    return s;
  }
  if (c.max_duration_s > kMaxRunDurationS) {
    return base::InvalidField("stop_if.max_duration_s", c.max_duration_s,
                              absl::StrCat("must be at most ", kMaxRunDurationS, " s (365 days)"));
  }
  if (absl::Status s = OffOrPositive("max_following_error_m", c.max_following_error_m, "length in m");
      !s.ok()) {
    return s;
  }
  if (absl::Status s = OffOrPositive("max_peak_torque_n_m", c.max_peak_torque_n_m, "torque in N m");
      !s.ok()) {
    return s;
  }
  if (c.drift_baseline_cycles < 1 || c.drift_baseline_cycles > 100000) {
    return base::InvalidField("stop_if.drift_baseline_cycles", c.drift_baseline_cycles,
                              "must be in [1, 100000] cycles (0: the default, 100)");
  }
  if (c.rate_drift_fraction != 0.0) {
    if (!(std::isfinite(c.rate_drift_fraction) && c.rate_drift_fraction > 0.0 &&
          c.rate_drift_fraction < 1.0)) {
      return base::InvalidField("stop_if.rate_drift_fraction", c.rate_drift_fraction,
                                "must be 0 (not checked) or a fraction in (0, 1): 0.05 is 5 %");
    }
    // One sample period over the cycle's: a drift finer than that is noise.
    const double resolution = sample_hz > 0.0 ? predicted_cycle_hz / sample_hz : 0.0;
    if (c.rate_drift_fraction < resolution) {
      return base::InvalidField(
          "stop_if.rate_drift_fraction", c.rate_drift_fraction,
          absl::StrFormat("is finer than the rate's resolution, %.3g (one %.4g ms sample of "
                          "the %.4g ms cycle predicted): give at least that",
                          resolution, 1e3 / sample_hz, 1e3 / predicted_cycle_hz));
    }
  }
  return absl::OkStatus();
}

std::optional<LimitCrossed> StopConditionWatch::Check(const CycleCompleted& row) {
  if (conditions_.max_following_error_m > 0.0 &&
      row.max_following_error_m > conditions_.max_following_error_m) {
    return LimitCrossed{"max_following_error_m", row.max_following_error_m,
                        conditions_.max_following_error_m, row.cycle};
  }
  if (conditions_.max_peak_torque_n_m > 0.0 && row.peak_torque_n_m > conditions_.max_peak_torque_n_m) {
    return LimitCrossed{"max_peak_torque_n_m", row.peak_torque_n_m,
                        conditions_.max_peak_torque_n_m, row.cycle};
  }
  if (conditions_.rms_over_rated_s > 0.0 && rated_ && row.period_s > 0.0) {
    const double rated_n_m = rated_(row.rms_speed_m_s);
    over_rated_s_ = row.rms_torque_n_m > rated_n_m ? over_rated_s_ + row.period_s : 0.0;
    if (over_rated_s_ >= conditions_.rms_over_rated_s) {
      LimitCrossed crossed{"rms_over_rated_s", over_rated_s_, conditions_.rms_over_rated_s,
                           row.cycle};
      crossed.rms_torque_n_m = row.rms_torque_n_m;
      crossed.rated_torque_n_m = rated_n_m;
      return crossed;
    }
  }
  if (conditions_.rate_drift_fraction <= 0.0 || !(row.period_s > 0.0)) return std::nullopt;
  const int64_t n = conditions_.drift_baseline_cycles;
  if (baseline_periods_ < n) {
    ++baseline_periods_;
    baseline_sum_s_ += row.period_s;
  }
  recent_s_.push_back(row.period_s);
  recent_sum_s_ += row.period_s;
  if (static_cast<int64_t>(recent_s_.size()) > n) {
    recent_sum_s_ -= recent_s_.front();
    recent_s_.pop_front();
  }
  if (baseline_periods_ < n || static_cast<int64_t>(recent_s_.size()) < n) return std::nullopt;
  // Mean rates [Hz] of the two windows; the sums are re-added now and then
  // so that rounding never builds up over 10^9 cycles.
  if (row.cycle % 100000 == 0) {
    recent_sum_s_ = 0.0;
    for (double p : recent_s_) recent_sum_s_ += p;
  }
  const double baseline_hz = static_cast<double>(n) / baseline_sum_s_;
  const double recent_hz = static_cast<double>(n) / recent_sum_s_;
  const double drift = (recent_hz - baseline_hz) / baseline_hz;
  if (std::fabs(drift) > conditions_.rate_drift_fraction) {
    LimitCrossed crossed{"rate_drift_fraction", drift, conditions_.rate_drift_fraction, row.cycle};
    crossed.baseline_hz = baseline_hz;
    crossed.recent_hz = recent_hz;
    crossed.window_cycles = n;
    return crossed;
  }
  return std::nullopt;
}

std::optional<LimitCrossed> StopConditionWatch::CheckDuration(double motion_time_s,
                                                              int64_t cycle) const {
  if (conditions_.max_duration_s > 0.0 && motion_time_s >= conditions_.max_duration_s) {
    return LimitCrossed{"max_duration_s", motion_time_s, conditions_.max_duration_s, cycle};
  }
  return std::nullopt;
}

std::string DescribeLimit(const LimitCrossed& l) {
  if (l.limit == "rate_drift_fraction") {
    return absl::StrFormat(
        "stop_if.rate_drift_fraction: the mean rate of cycles %d-%d, %.4f Hz, is %+.2f %% from "
        "that of cycles 1-%d, %.4f Hz, past the limit of %.2f %%, at cycle %d",
        l.cycle - l.window_cycles + 1, l.cycle, l.recent_hz, 100.0 * l.value, l.window_cycles,
        l.baseline_hz, 100.0 * l.bound, l.cycle);
  }
  if (l.limit == "max_following_error_m") {
    return absl::StrFormat(
        "stop_if.max_following_error_m: cycle %d's following error of %.4g mm is past the limit "
        "of %.4g mm",
        l.cycle, 1e3 * l.value, 1e3 * l.bound);
  }
  if (l.limit == "max_peak_torque_n_m") {
    return absl::StrFormat(
        "stop_if.max_peak_torque_n_m: cycle %d's peak torque of %.4g N m is past the limit of "
        "%.4g N m",
        l.cycle, l.value, l.bound);
  }
  if (l.limit == "rms_over_rated_s") {
    return absl::StrFormat(
        "stop_if.rms_over_rated_s: cycles over the rated torque for %.4g s, past the limit of "
        "%.4g s, at cycle %d (its RMS torque %.4g N m, rated %.4g N m at its RMS speed)",
        l.value, l.bound, l.cycle, l.rms_torque_n_m, l.rated_torque_n_m);
  }
  return absl::StrFormat("stop_if.max_duration_s: %.6g s of motion reached the limit of %.6g s in "
                         "cycle %d",
                         l.value, l.bound, l.cycle);
}

}  // namespace shuttle::server
