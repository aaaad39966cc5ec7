// Reversal-to-reversal measurement of the cycle rate from telemetry.
#include "shuttle/hal/cycle_meter.h"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace shuttle::hal {
namespace {

// Returns the velocity [m/s] of sample `i`: the reported one, or (when the
// record has none) the central difference of the positions.
double VelocityAt(const std::vector<AxisSample>& samples, size_t i, bool reported) {
  if (reported) return samples[i].velocity_m_s;
  const size_t lo = i == 0 ? 0 : i - 1;
  const size_t hi = std::min(i + 1, samples.size() - 1);
  const double dt = samples[hi].time_s - samples[lo].time_s;
  if (!(dt > 0.0)) return 0.0;
  return (samples[hi].position_m - samples[lo].position_m) / dt;
}

}  // namespace

CycleMeasurement MeasureCycles(const std::vector<AxisSample>& samples,
                               const CycleMeterOptions& options) {
  CycleMeasurement m;
  if (samples.size() < 2) return m;
  bool reported = false;
  for (const AxisSample& s : samples) reported = reported || s.velocity_m_s != 0.0;

  for (size_t i = 0; i < samples.size(); ++i) {
    m.peak_speed_m_s = std::max(m.peak_speed_m_s, std::fabs(VelocityAt(samples, i, reported)));
  }
  const double fraction = std::clamp(options.hysteresis_fraction, 1e-6, 1.0 - 1e-6);
  const double h = fraction * m.peak_speed_m_s;
  if (!(h > 0.0)) return m;

  // Schmitt trigger: 0 = not yet known, +1 = moving out, -1 = moving back.
  int direction = 0;
  double v_prev = VelocityAt(samples, 0, reported);
  for (size_t i = 1; i < samples.size(); ++i) {
    const double v = VelocityAt(samples, i, reported);
    if (v > h) {
      direction = 1;
    } else if (v < -h) {
      if (direction == 1) {
        // Where the velocity passed -h between samples i-1 and i.
        const double t0 = samples[i - 1].time_s;
        const double t1 = samples[i].time_s;
        const double w = v_prev != v ? std::clamp((v_prev + h) / (v_prev - v), 0.0, 1.0) : 1.0;
        m.reversal_times_s.push_back(t0 + w * (t1 - t0));
      }
      direction = -1;
    }
    v_prev = v;
  }

  for (size_t i = 1; i < m.reversal_times_s.size(); ++i) {
    m.periods_s.push_back(m.reversal_times_s[i] - m.reversal_times_s[i - 1]);
  }
  if (!m.periods_s.empty()) {
    m.mean_period_s = (m.reversal_times_s.back() - m.reversal_times_s.front()) /
                      static_cast<double>(m.periods_s.size());
    if (m.mean_period_s > 0.0) m.mean_rate_hz = 1.0 / m.mean_period_s;
  }
  return m;
}

}  // namespace shuttle::hal
