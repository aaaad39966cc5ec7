// Move sequencing of reciprocating vendor moves on a ClearPath-SC.
#include "shuttle/hal/clearpath/move_sequence.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "absl/strings/str_cat.h"
#include "shuttle/base/field_error.h"

namespace shuttle::hal::clearpath {
namespace {

// Returns `x` [ms] when finite and positive, else 0.
double NonNegative(double x) { return std::isfinite(x) && x > 0.0 ? x : 0.0; }

}  // namespace

int64_t MoveCount(const VendorMove& move) { return 2 * static_cast<int64_t>(move.cycles); }

PlannedMove PlannedMoveAt(const VendorMove& move, int64_t index) {
  PlannedMove planned;
  planned.index = index;
  const auto distance = static_cast<int32_t>(move.distance_counts);
  planned.counts = index % 2 == 0 ? distance : -distance;
  planned.dwell = DriveDwellMs(move) > 0;
  planned.cycle = static_cast<int>(index / 2);
  planned.ends_cycle = index % 2 == 1;
  return planned;
}

absl::Status ValidateForDrive(const VendorMove& move) {
  if (move.distance_counts > std::numeric_limits<int32_t>::max()) {
    return base::FieldOutOfRange(
        "distance_counts", move.distance_counts,
        absl::StrCat("the drive takes at most ", std::numeric_limits<int32_t>::max(),
                     " counts per move"));
  }
  return absl::OkStatus();
}

uint32_t DriveDwellMs(double dwell_ms) {
  return static_cast<uint32_t>(std::llround(NonNegative(dwell_ms)));
}

uint32_t DriveDwellMs(const VendorMove& move) {
  return DriveDwellMs(NonNegative(move.dwell_ms) + NonNegative(move.move_done_delay_ms));
}

absl::Duration MoveDoneTimeout(double duration_ms, double dwell_ms, double extra_delay_ms,
                               double factor, double margin_ms) {
  const double expected_ms =
      NonNegative(duration_ms) + NonNegative(dwell_ms) + NonNegative(extra_delay_ms);
  const double timeout_ms =
      std::max(1.0, NonNegative(factor)) * expected_ms + NonNegative(margin_ms);
  return absl::Milliseconds(timeout_ms);
}

}  // namespace shuttle::hal::clearpath
