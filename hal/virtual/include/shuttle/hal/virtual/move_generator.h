// The vendor's move generator, as an integrated servo runs it (METHOD.md
// section 7): a rest-to-rest trapezoid (or triangle, when the velocity limit
// is not reached) at the COMMANDED limits over the commanded distance,
// smoothed by the RAS filter (ras_filter.h: the smoothed command ends one
// RAS delay after the trapezoid); then Move Done: once the smoothed command
// has ended, a timer of the verify time runs while the position stays in
// the In Range window, restarting whenever it leaves; Move Done when it
// expires. Then the extra move-done delay and the dwell, and the next move:
// out +distance, back -distance, N cycles. (Whether a real drive's
// repeating move waits for Move Done is not public; this one does.)
//
// It also runs the controlled stop (a ramp from a given position and speed
// to rest) and holds a position. Motor-side units: [rad], [rad/s], [rad/s^2].
// No allocation; one Step() per servo tick.
#pragma once

#include <cstdint>

#include "shuttle/hal/virtual/ras_filter.h"

namespace shuttle::hal::virtual_stage {

// One rest-to-rest trapezoid (triangle when the distance is too short to
// reach the velocity limit) from 0 to `distance`.
class TrapezoidMove {
 public:
  TrapezoidMove() = default;
  // `distance_rad` >= 0, `vel_rad_s` > 0, `acc_rad_s2` > 0.
  TrapezoidMove(double distance_rad, double vel_rad_s, double acc_rad_s2);

  double duration_s() const { return duration_s_; }  // [s] rest to rest
  double peak_speed_rad_s() const { return peak_rad_s_; }
  // Evaluates the move at `t_s` [s] (clamped to [0, duration]).
  void At(double t_s, double& angle_rad, double& speed_rad_s, double& acc_rad_s2) const;

 private:
  double distance_rad_ = 0.0;
  double acc_rad_s2_ = 1.0;
  double peak_rad_s_ = 0.0;  // [rad/s] velocity limit, or the triangle's peak
  double ramp_s_ = 0.0;      // [s] accelerating (= decelerating) time
  double cruise_s_ = 0.0;    // [s] at peak speed
  double duration_s_ = 0.0;
};

// What the generator asks of the servo at one tick.
struct MotionCommand {
  double angle_rad = 0.0;    // [rad] motor angle from home
  double speed_rad_s = 0.0;  // [rad/s]
  double acc_rad_s2 = 0.0;   // [rad/s^2]
};

// A reciprocating sequence in motor units.
struct SequenceSettings {
  double distance_rad = 0.0;       // [rad] one way, > 0
  double vel_rad_s = 0.0;          // [rad/s] commanded velocity limit, > 0
  double acc_rad_s2 = 0.0;         // [rad/s^2] commanded acceleration limit, > 0
  double dwell_s = 0.0;            // [s] after each move, >= 0
  double move_done_delay_s = 0.0;  // [s] extra, after Move Done, >= 0
  double ras_delay_s = 0.0;        // [s] RAS filter window, >= 0 (0 = off)
  double move_done_verify_s = 0.0; // [s] Move Done verify time, >= 0
  int cycles = 1;                  // out-and-back repetitions, >= 1
};

class MoveGenerator {
 public:
  enum class Phase {
    kHold,       // holding `target`; nothing to do
    kProfile,    // running a move's trapezoid (through the RAS filter)
    kSmoothing,  // the trapezoid is over; the RAS filter's output is still moving
    kMoveDone,   // the command has ended: the verify timer runs while in the window
    kDoneDelay,  // Move Done: the extra move-done delay runs
    kDwell,      // move done: the dwell runs
    kRampStop,   // a controlled stop ramps the command to rest
  };

  // `dt_s` [s] > 0: the servo period.
  explicit MoveGenerator(double dt_s);

  // Holds `angle_rad` [rad] at rest (ends any sequence or ramp).
  void Hold(double angle_rad);
  // Starts `settings` from the held target.
  void Start(const SequenceSettings& settings);
  // Starts a controlled stop: from `angle_rad` [rad] at `speed_rad_s`
  // [rad/s], decelerating at `decel_rad_s2` [rad/s^2] > 0, then holds.
  void RampStop(double angle_rad, double speed_rad_s, double decel_rad_s2);
  // Advances one servo period. `in_window`: the measured position is within
  // the In Range window of target() (consulted in kMoveDone only).
  void Step(bool in_window);

  const MotionCommand& command() const { return command_; }
  Phase phase() const { return phase_; }
  double target_rad() const { return target_rad_; }  // [rad] where the move, ramp or hold ends
  // Returns whether the sequence has run all its moves (with their dwells)
  // or the ramp has stopped; false while one runs.
  bool finished() const { return finished_; }
  int completed_cycles() const { return static_cast<int>(completed_moves_ / 2); }
  int64_t completed_moves() const { return completed_moves_; }

 private:
  // Starts move number `completed_moves_` of the sequence from `target_rad_`.
  void StartNextMove();
  // Ends the current move (after its dwell): next move or finished.
  void EndMove();
  // Sets command_ to the RAS filter's output for the raw command `raw`.
  void Emit(const FilteredCommand& raw);

  const double dt_s_;
  SequenceSettings settings_;
  TrapezoidMove move_;
  RasFilter ras_;
  int64_t in_window_ticks_ = 0;  // periods in a row in the window, in kMoveDone
  Phase phase_ = Phase::kHold;
  MotionCommand command_;
  double move_origin_rad_ = 0.0;  // [rad] where the current move started
  double direction_ = 1.0;        // +1 out, -1 back
  double target_rad_ = 0.0;       // [rad]
  int64_t phase_ticks_ = 0;       // servo periods spent in the current phase
  int64_t completed_moves_ = 0;
  bool finished_ = true;
  // Ramp stop.
  double ramp_origin_rad_ = 0.0;
  double ramp_speed_rad_s_ = 0.0;   // [rad/s] signed, at the start of the ramp
  double ramp_decel_rad_s2_ = 0.0;  // [rad/s^2] > 0
};

}  // namespace shuttle::hal::virtual_stage
