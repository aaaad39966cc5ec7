// The drive's per-move timing: reading it at Enable and choosing, per field,
// the value read or the configured one.
#include "shuttle/hal/clearpath/drive_timing.h"

#include <cmath>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "shuttle/planner/drive_timing.h"

namespace shuttle::hal::clearpath {
namespace {

// Returns `read()`, or kNotRead when it throws.
template <typename Fn>
double ReadOrNaN(Fn&& read) {
  try {
    return read();
  } catch (...) {
    return ClearPathTimingReading::kNotRead;
  }
}

// A value read is used only inside the range the planner accepts
// (planner/drive_timing.h); otherwise the configured one stands, and the
// source says so (a prediction for the axis must never fail on a value
// nobody sent).
bool Usable(double x, double lo, double hi) { return std::isfinite(x) && x >= lo && x <= hi; }

}  // namespace

ClearPathTimingReading ReadDriveTiming(ClearPathNode& node) {
  ClearPathTimingReading reading;
  try {
    reading.ras_code = node.JerkLimitCode();
  } catch (...) {
    reading.ras_code.reset();
  }
  reading.ras_delay_ms = ReadOrNaN([&] { return node.JerkLimitDelayMs(); });
  reading.move_done_verify_ms = ReadOrNaN([&] { return node.MoveDoneVerifyMs(); });
  reading.in_range_window_counts = ReadOrNaN([&] { return node.InRangeWindowCounts(); });
  return reading;
}

DriveTiming ConfiguredDriveTiming(const ClearPathAxisConfig& config) {
  DriveTiming timing;
  timing.ras_delay_ms = config.ras_delay_ms;
  timing.move_done_verify_ms = config.move_done_verify_ms;
  timing.in_range_window_counts = config.in_range_window_counts;
  timing.source = kTimingConfigured;
  return timing;
}

DriveTiming ResolveDriveTiming(const ClearPathAxisConfig& config,
                               const ClearPathTimingReading& reading) {
  DriveTiming timing = ConfiguredDriveTiming(config);
  std::vector<std::string> configured;
  const auto take = [&configured](double read, double& field, const char* name, double lo,
                                  double hi) {
    if (Usable(read, lo, hi)) {
      field = read;
    } else {
      configured.push_back(name);
    }
  };
  take(reading.ras_delay_ms, timing.ras_delay_ms, "ras_delay_ms", 0.0, planner::kMaxRasDelayMs);
  take(reading.move_done_verify_ms, timing.move_done_verify_ms, "move_done_verify_ms", 0.0,
       planner::kMaxMoveDoneVerifyMs);
  take(reading.in_range_window_counts, timing.in_range_window_counts, "in_range_window_counts",
       1.0, planner::kMaxInRangeWindowCounts);
  if (configured.empty()) {
    timing.source = kTimingReadAtEnable;
  } else if (configured.size() == 3) {
    timing.source = kTimingConfigured;
  } else {
    timing.source =
        absl::StrCat(kTimingReadAtEnable, "; configured: ", absl::StrJoin(configured, ", "));
  }
  return timing;
}

}  // namespace shuttle::hal::clearpath
