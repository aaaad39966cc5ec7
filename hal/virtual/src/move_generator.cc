// The vendor move generator: trapezoids at the commanded limits through the
// RAS filter, Move Done by window and verify time, delay and dwell,
// reciprocation; and the controlled stop ramp.
#include "shuttle/hal/virtual/move_generator.h"

#include <algorithm>
#include <cmath>

namespace shuttle::hal::virtual_stage {

TrapezoidMove::TrapezoidMove(double distance_rad, double vel_rad_s, double acc_rad_s2)
    : distance_rad_(std::max(distance_rad, 0.0)), acc_rad_s2_(acc_rad_s2) {
  if (distance_rad_ * acc_rad_s2 >= vel_rad_s * vel_rad_s) {
    peak_rad_s_ = vel_rad_s;
    ramp_s_ = vel_rad_s / acc_rad_s2;
    cruise_s_ = distance_rad_ / vel_rad_s - ramp_s_;
  } else {
    ramp_s_ = std::sqrt(distance_rad_ / acc_rad_s2);
    peak_rad_s_ = acc_rad_s2 * ramp_s_;
    cruise_s_ = 0.0;
  }
  duration_s_ = 2.0 * ramp_s_ + cruise_s_;
}

void TrapezoidMove::At(double t_s, double& angle_rad, double& speed_rad_s,
                       double& acc_rad_s2) const {
  const double t = std::clamp(t_s, 0.0, duration_s_);
  const double a = acc_rad_s2_;
  if (t >= duration_s_) {
    angle_rad = distance_rad_;
    speed_rad_s = 0.0;
    acc_rad_s2 = 0.0;
  } else if (t < ramp_s_) {
    angle_rad = 0.5 * a * t * t;
    speed_rad_s = a * t;
    acc_rad_s2 = a;
  } else if (t < ramp_s_ + cruise_s_) {
    angle_rad = 0.5 * a * ramp_s_ * ramp_s_ + peak_rad_s_ * (t - ramp_s_);
    speed_rad_s = peak_rad_s_;
    acc_rad_s2 = 0.0;
  } else {
    const double left = duration_s_ - t;  // mirror of the ramp up
    angle_rad = distance_rad_ - 0.5 * a * left * left;
    speed_rad_s = a * left;
    acc_rad_s2 = -a;
  }
}

MoveGenerator::MoveGenerator(double dt_s) : dt_s_(dt_s) {}

void MoveGenerator::Hold(double angle_rad) {
  phase_ = Phase::kHold;
  target_rad_ = angle_rad;
  command_ = {angle_rad, 0.0, 0.0};
  ras_.Reset({angle_rad, 0.0, 0.0});
  phase_ticks_ = 0;
  finished_ = true;
}

void MoveGenerator::Start(const SequenceSettings& settings) {
  settings_ = settings;
  completed_moves_ = 0;
  finished_ = false;
  move_ = TrapezoidMove(settings.distance_rad, settings.vel_rad_s, settings.acc_rad_s2);
  ras_.Configure(static_cast<int>(std::lround(settings.ras_delay_s / dt_s_)));
  ras_.Reset({target_rad_, 0.0, 0.0});
  StartNextMove();
}

void MoveGenerator::RampStop(double angle_rad, double speed_rad_s, double decel_rad_s2) {
  phase_ = Phase::kRampStop;
  finished_ = false;
  phase_ticks_ = 0;
  ramp_origin_rad_ = angle_rad;
  ramp_speed_rad_s_ = speed_rad_s;
  ramp_decel_rad_s2_ = decel_rad_s2;
  const double stop_s = std::fabs(speed_rad_s) / decel_rad_s2;
  target_rad_ = angle_rad + 0.5 * speed_rad_s * stop_s;
  command_ = {angle_rad, speed_rad_s,
              speed_rad_s == 0.0 ? 0.0 : -std::copysign(decel_rad_s2, speed_rad_s)};
  ras_.Reset({command_.angle_rad, command_.speed_rad_s, command_.acc_rad_s2});
}

void MoveGenerator::StartNextMove() {
  direction_ = completed_moves_ % 2 == 0 ? 1.0 : -1.0;
  move_origin_rad_ = target_rad_;
  target_rad_ = move_origin_rad_ + direction_ * settings_.distance_rad;
  phase_ = Phase::kProfile;
  phase_ticks_ = 0;
  if (ras_.taps() == 1) {
    command_ = {move_origin_rad_, 0.0, direction_ * settings_.acc_rad_s2};
  } else {
    command_ = {ras_.output().angle_rad, ras_.output().speed_rad_s, ras_.output().acc_rad_s2};
  }
}

void MoveGenerator::Emit(const FilteredCommand& raw) {
  const FilteredCommand& out = ras_.Push(raw);
  command_ = {out.angle_rad, out.speed_rad_s, out.acc_rad_s2};
}

void MoveGenerator::EndMove() {
  ++completed_moves_;
  if (completed_moves_ >= 2 * static_cast<int64_t>(settings_.cycles)) {
    phase_ = Phase::kHold;
    phase_ticks_ = 0;
    command_ = {target_rad_, 0.0, 0.0};
    finished_ = true;
    return;
  }
  StartNextMove();
}

void MoveGenerator::Step(bool in_window) {
  ++phase_ticks_;
  const double t = static_cast<double>(phase_ticks_) * dt_s_;
  // A tiny allowance so that durations that are whole periods end on time.
  const double eps = 1e-9;
  switch (phase_) {
    case Phase::kHold:
      return;
    case Phase::kProfile: {
      double angle = 0.0, speed = 0.0, acc = 0.0;
      move_.At(t, angle, speed, acc);
      if (t < move_.duration_s() - eps) {
        Emit({move_origin_rad_ + direction_ * angle, direction_ * speed, direction_ * acc});
        return;
      }
      phase_ = Phase::kSmoothing;
      phase_ticks_ = 0;
      [[fallthrough]];
    }
    case Phase::kSmoothing:
      Emit({target_rad_, 0.0, 0.0});
      if (!ras_.settled()) return;
      phase_ = Phase::kMoveDone;
      phase_ticks_ = 0;
      in_window_ticks_ = 0;
      return;
    case Phase::kMoveDone:
      // The verify timer restarts whenever the position leaves the window.
      in_window_ticks_ = in_window ? in_window_ticks_ + 1 : 0;
      if (!in_window || static_cast<double>(in_window_ticks_ - 1) * dt_s_ <
                            settings_.move_done_verify_s - eps) {
        return;
      }
      phase_ = Phase::kDoneDelay;
      phase_ticks_ = 0;
      [[fallthrough]];
    case Phase::kDoneDelay:
      if (static_cast<double>(phase_ticks_) * dt_s_ < settings_.move_done_delay_s - eps) return;
      phase_ = Phase::kDwell;
      phase_ticks_ = 0;
      [[fallthrough]];
    case Phase::kDwell:
      if (static_cast<double>(phase_ticks_) * dt_s_ < settings_.dwell_s - eps) return;
      EndMove();
      return;
    case Phase::kRampStop: {
      const double stop_s = std::fabs(ramp_speed_rad_s_) / ramp_decel_rad_s2_;
      if (t >= stop_s) {
        command_ = {target_rad_, 0.0, 0.0};
        ras_.Reset({target_rad_, 0.0, 0.0});
        phase_ = Phase::kHold;
        phase_ticks_ = 0;
        finished_ = true;
        return;
      }
      const double decel = -std::copysign(ramp_decel_rad_s2_, ramp_speed_rad_s_);
      command_ = {ramp_origin_rad_ + ramp_speed_rad_s_ * t + 0.5 * decel * t * t,
                  ramp_speed_rad_s_ + decel * t, decel};
      ras_.Reset({command_.angle_rad, command_.speed_rad_s, command_.acc_rad_s2});
      return;
    }
  }
}

}  // namespace shuttle::hal::virtual_stage
