// The drive's per-move timing: validation, the band's ends, the overhead model.
#include "shuttle/planner/drive_timing.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"
#include "shuttle/base/field_error.h"
#include "shuttle/base/status_macros.h"

namespace shuttle::planner {
namespace {

absl::Status CheckRange(const char* field, const std::optional<double>& value, double lo, double hi,
                        const char* unit) {
  if (!value || (std::isfinite(*value) && *value >= lo && *value <= hi)) {
    return absl::OkStatus();
  }
  return base::InvalidField(field, *value, absl::StrCat("must be in [", lo, ", ", hi, "] ", unit));
}

}  // namespace

absl::Status DriveTimingSettings::Validate() const {
  SHUTTLE_RETURN_IF_ERROR(CheckRange("ras_delay_ms", ras_delay_ms, 0.0, kMaxRasDelayMs, "ms"));
  SHUTTLE_RETURN_IF_ERROR(
      CheckRange("move_done_verify_ms", move_done_verify_ms, 0.0, kMaxMoveDoneVerifyMs, "ms"));
  SHUTTLE_RETURN_IF_ERROR(CheckRange("in_range_window_counts", in_range_window_counts, 1.0,
                                     kMaxInRangeWindowCounts, "counts"));
  SHUTTLE_RETURN_IF_ERROR(
      CheckRange("per_move_overhead_ms", per_move_overhead_ms, 0.0, kMaxPerMoveOverheadMs, "ms"));
  return CheckRange("overhead_correction_ms", overhead_correction_ms, -kMaxCalibratedOverheadMs,
                    kMaxCalibratedOverheadMs, "ms");
}

DriveTimingSettings DriveTimingSettings::Or(const DriveTimingSettings& fallback) const {
  DriveTimingSettings out = *this;
  if (!out.ras_delay_ms) out.ras_delay_ms = fallback.ras_delay_ms;
  if (!out.move_done_verify_ms) out.move_done_verify_ms = fallback.move_done_verify_ms;
  if (!out.in_range_window_counts) out.in_range_window_counts = fallback.in_range_window_counts;
  if (!out.per_move_overhead_ms) out.per_move_overhead_ms = fallback.per_move_overhead_ms;
  if (!out.overhead_correction_ms) out.overhead_correction_ms = fallback.overhead_correction_ms;
  return out;
}

DriveTimingValues ResolveTiming(const DriveTimingSettings& s, const DriveTimingValues& unset) {
  return {s.ras_delay_ms.value_or(unset.ras_delay_ms),
          s.move_done_verify_ms.value_or(unset.move_done_verify_ms),
          s.in_range_window_counts.value_or(unset.in_range_window_counts)};
}

double PerMoveOverheadS(double commanded_move_s, double tracked_move_s, double window_entry_s,
                        const DriveTimingValues& timing, double move_done_delay_s) {
  const double ras_s = 1e-3 * timing.ras_delay_ms;
  const double start_s = std::max(commanded_move_s + ras_s,
                                  tracked_move_s + std::max(0.5 * ras_s - window_entry_s, 0.0));
  return (start_s - tracked_move_s) + 1e-3 * timing.move_done_verify_ms + move_done_delay_s;
}

}  // namespace shuttle::planner
