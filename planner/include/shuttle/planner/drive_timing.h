// The drive's own timing: what an integrated servo (Teknic ClearPath-SC and
// the like) adds to every move beyond the profile it commands
// (METHOD.md section 7), and the model the prediction uses for it.
//
// Vendor facts the defaults and ranges come from (Teknic's public
// sFoundation SDK and its reference manual, S-FoundationRef):
//  - RAS (Regressive Auto-Spline) jerk limiting smooths every commanded
//    profile; the delay it adds to a move is Motion.JrkLimitDelay (parameter
//    57, ms), set by the level Motion.JrkLimit (parameter 63). The SDK's
//    level table maps codes 0..6 to off, 3, 5, 9, 15, 24, 44 ms; the SDK's
//    examples set code 3 (9 ms; drives read it back as about 10 ms); an older
//    SDK's ship-out defaults set the 3 ms level. The out-of-box level of a
//    given motor is not documented.
//  - Move Done: when the command has ended, a timer of the Move Done time
//    constant (the verify time, parameter 92) runs; each time the position
//    tracking error leaves the In Range window the timer restarts; Move Done
//    is asserted when it expires. The manual's example: window 10 counts,
//    verify time about 10 ms. Whether a repeating move waits for Move Done
//    before its dwell is not public.
//  - MovePosnDurationMsec, the vendor's own estimate of a move, is the
//    trapezoid time plus JrkLimitDelay plus the Move Done time constant.
//
// The model (PerMoveOverhead). One move, rest to rest, of stroke D:
//  - T_cmd: the commanded trapezoid at the vendor limits;
//  - T_track >= T_cmd: that command as the axis can follow it under the
//    torque envelope (vendor.h): where the envelope falls short the axis
//    lags and arrives late;
//  - the RAS filter is taken as a moving average of width r = ras_delay over
//    the command: the smoothed command ends exactly r after T_cmd, and a
//    command the axis cannot follow starts r/2 late (the filter's mean
//    delay) and is then followed on the envelope. The axis therefore
//    arrives at T_arrive = max(T_cmd + r, T_track + r/2);
//  - the Move Done timer starts once the command has ended (T_cmd + r) and
//    the axis is in the In Range window of w counts. An axis that follows
//    the command is in the window when the command ends; a lagging one
//    enters it on its final braking, delta = sqrt(2 w / a_end) before it
//    arrives (a_end: the braking at rest, min(a_cmd, braking envelope)). It
//    is assumed to stay in the window (an ideal tracker: no overshoot, no
//    servo tail). The timer is taken to start no earlier than the tracked
//    arrival T_track either (a next move never starts before the axis has
//    arrived, so no prediction exceeds the stroke's time-optimal rate), so
//    Move Done is asserted one verify time v after
//        T_start = max(T_cmd + r, T_track + max(r/2 - delta, 0)),
//    and the next move starts after the user's extra delay and the dwell.
// So the overhead the drive adds beyond the tracked profile is
//   per_move_overhead = (T_start + v - T_track) + move_done_delay >= 0,
// and one cycle is 2 (T_track + per_move_overhead + dwell).
// What the model leaves out: the servo's own settling tail and any
// overshoot past the window (a real servo adds some), the shape of the
// drive's spline (it is not published), and host latency (the drive queues
// the moves). A calibrated per_move_overhead (from a measured rate or a
// recorded run) replaces the modelled one as a whole.
#pragma once

#include <optional>

#include "absl/status/status.h"

namespace shuttle::planner {

// [ms] RAS delay assumed when not given: the 3 ms level, an older SDK's
// ship-out default.
inline constexpr double kDefaultRasDelayMs = 3.0;
// [ms] The band's range of an unknown RAS delay: off up to the SDK
// examples' level (code 3, 9 ms in the table, about 10 ms read back).
inline constexpr double kRasDelayBandLowMs = 0.0;
inline constexpr double kRasDelayBandHighMs = 10.0;
// [ms] Highest RAS delay accepted: the table's top level (44 ms) read back
// with margin.
inline constexpr double kMaxRasDelayMs = 60.0;

// [ms] Move Done verify time assumed when not given: the manual's example.
inline constexpr double kDefaultMoveDoneVerifyMs = 10.0;
// [ms] The band's range of an unknown verify time: 0 (the repeating move
// does not wait for Move Done: not public) up to twice the manual's example.
inline constexpr double kMoveDoneVerifyBandLowMs = 0.0;
inline constexpr double kMoveDoneVerifyBandHighMs = 20.0;
// [ms] Highest verify time accepted.
inline constexpr double kMaxMoveDoneVerifyMs = 1000.0;

// [counts] In Range window assumed when not given: the manual's example.
inline constexpr double kDefaultInRangeWindowCounts = 10.0;
inline constexpr double kMaxInRangeWindowCounts = 100000.0;

// [ms] Highest per-move overhead accepted as an override.
inline constexpr double kMaxPerMoveOverheadMs = 60000.0;
// [ms] The most a drive can plausibly add to a move by itself: the top RAS
// delay and the longest verify time, with 40 ms for the servo to settle. A
// calibration (a measured rate fitted as the drive's overhead) outside
// [0, this] measured something else (a stall, a paused host), and its
// correction lies within +-this.
inline constexpr double kMaxCalibratedOverheadMs = kMaxRasDelayMs + kMaxMoveDoneVerifyMs + 40.0;

// The drive timing of a request: each value unset = not known (the default
// for the point prediction, the band's range for its low and high).
struct DriveTimingSettings {
  std::optional<double> ras_delay_ms;            // [ms] in [0, kMaxRasDelayMs]
  std::optional<double> move_done_verify_ms;     // [ms] in [0, kMaxMoveDoneVerifyMs]
  std::optional<double> in_range_window_counts;  // [counts] in [1, kMaxInRangeWindowCounts]
  // [ms] Replaces the modelled overhead as a whole (e.g. a calibrated
  // value), in [0, kMaxPerMoveOverheadMs]; the band then collapses to it.
  std::optional<double> per_move_overhead_ms;
  // [ms] Added to the modelled overhead (a calibration's fitted minus
  // modelled value: it corrects the model rather than freezing one value,
  // so settings with another lag keep theirs), in [-kMaxCalibratedOverheadMs,
  // kMaxCalibratedOverheadMs]; the total is kept >= 0. Ignored when
  // per_move_overhead_ms is given.
  std::optional<double> overhead_correction_ms;

  // Checks every value given; a field error names the field ("ras_delay_ms")
  // and its value.
  absl::Status Validate() const;
  // Returns `this` with every unset value taken from `fallback`.
  DriveTimingSettings Or(const DriveTimingSettings& fallback) const;
};

// Resolved timing of one prediction: a point, or one end of the band.
struct DriveTimingValues {
  double ras_delay_ms = kDefaultRasDelayMs;
  double move_done_verify_ms = kDefaultMoveDoneVerifyMs;
  double in_range_window_counts = kDefaultInRangeWindowCounts;
};

// What an unset value stands for: the defaults (the point prediction), the
// top of each band range (the band's slow end), the bottom (its fast end).
// The window is no band term: its default at both ends.
inline constexpr DriveTimingValues kPointTiming{};
inline constexpr DriveTimingValues kSlowTiming{kRasDelayBandHighMs, kMoveDoneVerifyBandHighMs,
                                               kDefaultInRangeWindowCounts};
inline constexpr DriveTimingValues kFastTiming{kRasDelayBandLowMs, kMoveDoneVerifyBandLowMs,
                                               kDefaultInRangeWindowCounts};

// Returns the values `settings` give, each unset one from `unset`.
DriveTimingValues ResolveTiming(const DriveTimingSettings& settings,
                                const DriveTimingValues& unset);

// The overhead [s] the drive adds to one move beyond the tracked profile
// (see the model above): `commanded_move_s` T_cmd, `tracked_move_s` T_track
// >= T_cmd, `window_entry_s` delta (the lagging axis's time in the window
// before it arrives), plus the user's `move_done_delay_s`.
double PerMoveOverheadS(double commanded_move_s, double tracked_move_s, double window_entry_s,
                        const DriveTimingValues& timing, double move_done_delay_s);

}  // namespace shuttle::planner
