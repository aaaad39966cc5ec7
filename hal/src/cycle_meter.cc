// Mid-stroke crossing measurement of the cycle rate from telemetry.
#include "shuttle/hal/cycle_meter.h"

#include <algorithm>
#include <cmath>

namespace shuttle::hal {

CycleMeter::CycleMeter(double start_position_m, double stroke_m, const CycleMeterOptions& options)
    : mid_m_(start_position_m + 0.5 * stroke_m),
      hysteresis_m_(std::clamp(options.hysteresis_fraction, 1e-6, 0.5 - 1e-6) *
                    std::fabs(stroke_m)),
      keep_history_(options.keep_history) {}

std::optional<double> CycleMeter::Add(const AxisSample& sample) {
  std::optional<double> period;
  double speed = std::fabs(sample.velocity_m_s);
  if (sample.velocity_m_s == 0.0 && have_previous_ && sample.time_s > previous_.time_s) {
    // A backend that reports no velocity: the position's backward difference.
    speed =
        std::fabs(sample.position_m - previous_.position_m) / (sample.time_s - previous_.time_s);
  }
  m_.peak_speed_m_s = std::max(m_.peak_speed_m_s, speed);
  if (have_previous_ && armed_ && previous_.position_m < mid_m_ && sample.position_m >= mid_m_) {
    const double w = (mid_m_ - previous_.position_m) / (sample.position_m - previous_.position_m);
    const double t = previous_.time_s + w * (sample.time_s - previous_.time_s);
    if (m_.crossings > 0) {
      period = t - m_.last_crossing_s;
      if (keep_history_) m_.periods_s.push_back(*period);
    } else {
      m_.first_crossing_s = t;
    }
    if (keep_history_) m_.crossing_times_s.push_back(t);
    m_.last_crossing_s = t;
    ++m_.crossings;
    armed_ = false;
    if (m_.crossings > 1) {
      m_.mean_period_s =
          (m_.last_crossing_s - m_.first_crossing_s) / static_cast<double>(m_.crossings - 1);
      m_.mean_rate_hz = m_.mean_period_s > 0.0 ? 1.0 / m_.mean_period_s : 0.0;
    }
  }
  if (sample.position_m < mid_m_ - hysteresis_m_) armed_ = true;
  previous_ = sample;
  have_previous_ = true;
  return period;
}

CycleMeasurement MeasureCycles(const std::vector<AxisSample>& samples,
                               const CycleMeterOptions& options) {
  if (samples.size() < 2) return {};
  const auto [lo, hi] = std::minmax_element(
      samples.begin(), samples.end(),
      [](const AxisSample& a, const AxisSample& b) { return a.position_m < b.position_m; });
  const double stroke_m = hi->position_m - lo->position_m;
  if (!(stroke_m > 0.0)) return {};
  CycleMeter meter(lo->position_m, stroke_m, options);
  for (const AxisSample& s : samples) meter.Add(s);
  return meter.measurement();
}

}  // namespace shuttle::hal
