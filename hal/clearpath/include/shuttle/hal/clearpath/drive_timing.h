// The drive's per-move timing settings: what the backend reads from a
// ClearPath-SC at Enable (its RAS jerk limit and the delay it adds, the
// Move Done time constant and In Range window), and the DriveTiming that
// ClearPathAxis describes, per field the value read or the configured one.
//
// These settings only describe the drive: the move-done timeouts need none
// of them, because the drive's MovePosnDurationMsec already holds the RAS
// delay and the Move Done time constant.
#pragma once

#include <cstdint>
#include <limits>
#include <optional>

#include "shuttle/hal/axis.h"
#include "shuttle/hal/clearpath/clearpath_config.h"
#include "shuttle/hal/clearpath/clearpath_node.h"

namespace shuttle::hal::clearpath {

// DriveTiming::source of the configured values.
inline constexpr char kTimingConfigured[] = "configured";
// DriveTiming::source of the values read at Enable.
inline constexpr char kTimingReadAtEnable[] = "read from the drive at enable";

// The timing settings as read from the drive; NaN (or nullopt) where a
// setting was not read or its read failed.
struct ClearPathTimingReading {
  static constexpr double kNotRead = std::numeric_limits<double>::quiet_NaN();

  std::optional<uint32_t> ras_code;          // [RAS level code] Motion.JrkLimit
  double ras_delay_ms = kNotRead;            // [ms] Motion.JrkLimitDelay
  double move_done_verify_ms = kNotRead;     // [ms] Move Done time constant
  double in_range_window_counts = kNotRead;  // [counts] In Range window
};

// Reads the four settings through `node`. A read that throws leaves its
// field unread and does not stop the others (a lost link shows on the next
// call that needs the drive). The caller serialises node calls.
ClearPathTimingReading ReadDriveTiming(ClearPathNode& node);

// Returns the configured timing (ras_delay_ms, move_done_verify_ms,
// in_range_window_counts), source kTimingConfigured.
DriveTiming ConfiguredDriveTiming(const ClearPathAxisConfig& config);

// Returns the timing to describe after an Enable read `reading`: per field
// the value read when it is finite and >= 0, else the configured one. The
// source is kTimingReadAtEnable when all three were read, kTimingConfigured
// when none was, else kTimingReadAtEnable followed by "; configured: " and
// the names of the configured fields.
DriveTiming ResolveDriveTiming(const ClearPathAxisConfig& config,
                               const ClearPathTimingReading& reading);

}  // namespace shuttle::hal::clearpath
