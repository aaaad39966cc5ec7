// Move sequencing of a vendor-style reciprocating move on a ClearPath-SC:
// N cycles are 2N relative moves, +distance then -distance, each followed by
// the drive's dwell; and the timeout within which each must report done.
#pragma once

#include <cstdint>

#include "absl/status/status.h"
#include "absl/time/time.h"
#include "shuttle/hal/axis.h"

namespace shuttle::hal::clearpath {

// One relative move of the sequence, as the drive is asked to run it.
struct PlannedMove {
  int64_t index = 0;        // 0-based position in the sequence, < 2 * cycles
  int32_t counts = 0;       // [counts] signed relative distance
  bool dwell = false;       // the drive dwells DwellMs after this move
  int cycle = 0;            // 0-based cycle this move belongs to
  bool ends_cycle = false;  // the return move: the cycle is complete when it is done
};

// Returns the number of moves in `move`: two per cycle.
int64_t MoveCount(const VendorMove& move);

// Returns move `index` of `move`: +distance_counts on even indices,
// -distance_counts on odd ones, with the dwell flag set when the drive
// dwells (DriveDwellMs(move) > 0).
// `move.distance_counts` must fit in int32 (see ValidateForDrive).
PlannedMove PlannedMoveAt(const VendorMove& move, int64_t index);

// Checks what the drive adds to ValidateVendorMove: the distance fits the
// drive's 32-bit move command.
absl::Status ValidateForDrive(const VendorMove& move);

// Returns the dwell [ms] as the drive takes it (Motion.DwellMs is whole
// milliseconds): `dwell_ms` [ms] rounded to the nearest millisecond.
uint32_t DriveDwellMs(double dwell_ms);
// The dwell the drive is programmed with for `move`: its dwell and its
// extra per-move delay (the drive waits both after each move), rounded so.
uint32_t DriveDwellMs(const VendorMove& move);

// Returns how long to wait for one move to report done: `factor` * (the
// expected move time `duration_ms` + `dwell_ms` + `extra_delay_ms`) +
// `margin_ms`, all [ms]. `duration_ms` is the drive's own figure
// (Motion.MovePosnDurationMsec), which already holds the jerk-limit delay
// (JrkLimitDelay) and the Move Done time constant, so neither is added
// here; `extra_delay_ms` is only a delay the user adds on top.
// Negative or non-finite inputs count as 0.
absl::Duration MoveDoneTimeout(double duration_ms, double dwell_ms, double extra_delay_ms,
                               double factor, double margin_ms);

}  // namespace shuttle::hal::clearpath
