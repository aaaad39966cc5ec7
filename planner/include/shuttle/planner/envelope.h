// The torque envelope: what the motor can give after friction, against speed
// (METHOD.md §1), as piecewise-affine angular accelerations for the closed
// forms of §6.
#pragma once

#include <limits>

#include "absl/container/inlined_vector.h"
#include "absl/status/statusor.h"
#include "shuttle/planner/motor.h"
#include "shuttle/planner/stage.h"

namespace shuttle::planner {

// value(speed) = c0 + c1 * speed on [speed_lo, speed_hi].
// Speeds in [rad/s]; the value's unit is the owner's (here [rad/s^2]).
struct AffineSegment {
  double speed_lo = 0.0;  // [rad/s]
  double speed_hi = 0.0;  // [rad/s]
  double c0 = 0.0;
  double c1 = 0.0;
  double At(double speed) const { return c0 + c1 * speed; }
};

// Few curves have more than a handful of points: keep segments inline.
using AffineSegments = absl::InlinedVector<AffineSegment, 12>;

enum class Clamp {
  kAtLeast,  // max(value, level): a floor
  kAtMost,   // min(value, level): a cap
};

// Returns `segments` with every value clamped to the level, each piece split
// where it crosses it. Sets *first_clamped_rad_s, when given, to the lowest
// speed [rad/s] where the level sets the value (+inf if nowhere).
AffineSegments ClampSegments(const AffineSegments& segments, double level, Clamp kind,
                             double* first_clamped_rad_s = nullptr);

struct EnvelopeOptions {
  TorqueLevel level = TorqueLevel::kPeak;
  bool friction = true;  // false: no Coulomb or viscous friction in the model
};

class TorqueEnvelope {
 public:
  // Builds the envelope of a validated stage; fails if the motor cannot
  // overcome friction at standstill or the requested curve is missing.
  static absl::StatusOr<TorqueEnvelope> Create(const StageModel& stage,
                                               const EnvelopeOptions& options);

  double inertia_kg_m2() const { return inertia_kg_m2_; }
  double speed_cap_rad_s() const { return speed_cap_rad_s_; }  // the motor's speed limit
  double coulomb_n_m() const { return coulomb_n_m_; }          // 0 without friction
  double viscous_n_m_s_per_rad() const { return viscous_; }    // 0 without friction
  double torque_floor_n_m() const { return floor_n_m_; }

  // Friction torque opposing motion at speed [rad/s], signed like the speed [N m].
  double FrictionTorque(double speed_rad_s) const;
  // The effective motor curve T_m'(w) = max(T_m(w), tau_c + b w + floor) [N m].
  double MotorTorque(double speed_rad_s) const;
  // Net torque available to accelerate at |speed|: T_eff = max(T_m - tau_c - b w, floor) [N m].
  double DriveTorque(double speed_rad_s) const;
  // Net torque available to brake at |speed|: T_m' + tau_c + b w [N m].
  double BrakeTorque(double speed_rad_s) const;
  // True where the torque floor, not the motor curve, sets DriveTorque.
  bool FloorActive(double speed_rad_s) const;
  // T_m(w) - tau_c - b w at speed w >= 0 [N m] and its slope [N m s/rad],
  // on the motor piece that holds w, found from `piece` (a cursor into the
  // pieces: start it at 0; stepping speeds reuse it). The arithmetic of
  // DriveTorque and FloorActive: max(torque_n_m, torque_floor_n_m()) is
  // DriveTorque(w) to the bit, and torque_n_m < torque_floor_n_m() is
  // FloorActive(w).
  struct RawDrive {
    double torque_n_m;
    double slope_n_m_s_per_rad;
  };
  RawDrive RawDriveAt(double speed_rad_s, size_t& piece) const {
    while (piece > 0 && speed_rad_s <= motor_[piece - 1].speed_hi) --piece;
    while (piece + 1 < motor_.size() && speed_rad_s > motor_[piece].speed_hi) ++piece;
    const AffineSegment& s = motor_[piece];
    return {s.At(speed_rad_s) - coulomb_n_m_ - viscous_ * speed_rad_s, s.c1 - viscous_};
  }

  // The lowest speed [rad/s] from which the floor sets DriveTorque; +inf if
  // it never does below the cap. A motion faster than this leans on the floor.
  double floor_from_rad_s() const { return floor_from_rad_s_; }

  // DriveTorque / I_eff and BrakeTorque / I_eff [rad/s^2] as affine pieces
  // covering [0, speed_cap] contiguously.
  const AffineSegments& drive_acceleration() const { return drive_; }
  const AffineSegments& brake_acceleration() const { return brake_; }

 private:
  TorqueEnvelope() = default;

  // Returns the segment of `segments` that holds |speed| (the last one past the cap).
  static const AffineSegment& SegmentAt(const AffineSegments& segments, double speed_rad_s);

  AffineSegments motor_;  // T_m(w) [N m], the manufacturer's curve on [0, speed_cap]
  double inertia_kg_m2_ = 0.0;
  double speed_cap_rad_s_ = 0.0;
  double coulomb_n_m_ = 0.0;
  double viscous_ = 0.0;
  double floor_n_m_ = 0.0;
  double floor_from_rad_s_ = std::numeric_limits<double>::infinity();
  AffineSegments drive_;
  AffineSegments brake_;
};

}  // namespace shuttle::planner
