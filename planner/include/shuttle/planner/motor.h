// Motor model: torque-speed curves (peak and rated) and the motor facts the
// planner needs (rotor inertia, speed limit, encoder resolution).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "absl/status/status.h"

namespace shuttle::planner {

// Which of the manufacturer's curves bounds the torque.
enum class TorqueLevel {
  kPeak,   // short bursts (intermittent region)
  kRated,  // continuous operation
};

// One manufacturer data point.
struct CurvePoint {
  double speed_rpm = 0.0;   // [rpm], >= 0
  double torque_n_m = 0.0;  // [N m], >= 0
};

// The most points a curve may have: a lookup scans them, and a plan looks
// up thousands of times, so the bound bounds a plan's cost (measured in the
// README's "Limits").
inline constexpr size_t kMaxCurvePoints = 256;

// A torque-speed curve: points at strictly increasing speeds starting at
// 0 rpm, linearly interpolated, zero beyond the last point; at most
// kMaxCurvePoints of them.
struct TorqueSpeedCurve {
  std::vector<CurvePoint> points;

  // Returns the torque [N m] at |speed_rad_s| [rad/s].
  double TorqueAt(double speed_rad_s) const;
  // Returns the speed of the last point [rad/s]; 0 for an empty curve.
  double LastSpeedRadPerS() const;
  bool empty() const { return points.empty(); }

  // Checks the curve; `field` is its path in the caller's struct ("peak"),
  // the start of every field error's path.
  absl::Status Validate(const std::string& field) const;
};

// Where a curve comes from: a motor file's '#@ peak_curve = ...' and
// '#@ rated_curve = ...' facts (measured, datasheet, estimate), or a request.
enum class CurveSource { kUnstated, kMeasured, kDatasheet, kEstimate, kRequest };

struct MotorModel {
  std::string name;                      // catalogue name, e.g. "teknic-clearpath-schp-3426"
  CurveSource peak_source = CurveSource::kUnstated;
  CurveSource rated_source = CurveSource::kUnstated;
  std::string notes;                     // provenance and caveats, kept with the data
  TorqueSpeedCurve peak;                 // required
  TorqueSpeedCurve rated;                // optional: empty when the maker gives none
  double rotor_inertia_kg_m2 = 0.0;      // [kg m^2], >= 0
  double max_speed_rpm = 3000.0;         // [rpm], the speed cap used by the planner, > 0
  double encoder_counts_per_rev = 6400;  // [counts/rev], > 0
  // The thermal and energy models' constants from the maker's data (motor
  // file facts '#@ thermal_time_constant_s', '#@ motor_constant_n_m_per_sqrt_w');
  // unset: not known, and a plan uses (and says it uses) a placeholder.
  std::optional<double> thermal_time_constant_s;        // [s] winding heating, in [1e-3, 1e7]
  std::optional<double> motor_constant_n_m_per_sqrt_w;  // [N m/sqrt(W)] k_t/sqrt(R), in [1e-6, 1e6]

  // Returns the curve for `level`.
  const TorqueSpeedCurve& Curve(TorqueLevel level) const;
  // Checks every field; messages name the field and the value.
  absl::Status Validate() const;
};

const char* TorqueLevelName(TorqueLevel level);

}  // namespace shuttle::planner
