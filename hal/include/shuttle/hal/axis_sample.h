// What an axis measures: one telemetry sample and its alert bits.
#pragma once

#include <cstdint>

namespace shuttle::hal {

// One telemetry sample.
struct AxisSample {
  double time_s = 0.0;                // [s] since the motion started (axis clock)
  double position_m = 0.0;            // [m] measured (encoder), from home
  double velocity_m_s = 0.0;          // [m/s] measured
  double torque_n_m = 0.0;            // [N m] motor torque (commanded current, measured)
  double commanded_position_m = 0.0;  // [m] the move generator's position
  uint32_t alerts = 0;                // backend alert bits (AxisAlert)
};

// Alert bits in AxisSample::alerts and AxisStatus::alerts.
enum AxisAlert : uint32_t {
  kAlertNone = 0,
  kAlertTrackingError = 1u << 0,  // following error past the limit: shutdown
  kAlertTravelLimit = 1u << 1,    // position past the travel limits
  kAlertLinkLost = 1u << 2,       // no answer from the drive
  kAlertEStop = 1u << 3,          // e-stop input or request
  kAlertTorqueSaturated = 1u << 4,  // torque at the envelope (warning, not a fault)
  kAlertHostWatchdog = 1u << 5,   // the host was silent past the watchdog: ramped to a stop
};

}  // namespace shuttle::hal
