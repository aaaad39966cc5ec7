// Validation of VirtualAxisConfig.
#include "shuttle/hal/virtual/virtual_config.h"

#include <cmath>

#include "absl/strings/str_cat.h"
#include "shuttle/base/status_macros.h"
#include "shuttle/hal/config_fields.h"

namespace shuttle::hal::virtual_stage {
namespace {

constexpr ConfigFields kFields("virtual");

// Checks an optional fault time [s].
absl::Status CheckFaultTime(const char* field, const std::optional<double>& t) {
  if (t.has_value() && !(std::isfinite(*t) && *t >= 0.0))
    return kFields.Bad(field, *t, "must be >= 0 s");
  return absl::OkStatus();
}

}  // namespace

absl::Status VirtualAxisConfig::Validate() const {
  if (axis_name.empty()) return kFields.Bad("axis_name", "\"\"", "must not be empty");
  SHUTTLE_RETURN_IF_ERROR(stage.Validate());
  if (stage.motor.Curve(torque_level).empty()) {
    return kFields.Bad("torque_level", planner::TorqueLevelName(torque_level),
                       "the stage's motor has no such curve");
  }
  if (!(std::isfinite(servo_rate_hz) && servo_rate_hz >= 1000.0 && servo_rate_hz <= 100000.0)) {
    return kFields.Bad("servo_rate_hz", servo_rate_hz, "must be in [1000, 100000] Hz");
  }
  if (!(std::isfinite(telemetry_rate_hz) && telemetry_rate_hz > 0.0 &&
        telemetry_rate_hz <= servo_rate_hz)) {
    return kFields.Bad("telemetry_rate_hz", telemetry_rate_hz, "must be in (0, servo_rate_hz] Hz");
  }
  if (telemetry_buffer_samples < 16 || telemetry_buffer_samples > 10000000) {
    return kFields.Bad("telemetry_buffer_samples", telemetry_buffer_samples,
                       "must be in [16, 10000000]");
  }
  if (!(std::isfinite(servo_bandwidth_hz) && servo_bandwidth_hz > 0.0 &&
        servo_bandwidth_hz <= servo_rate_hz / 20.0)) {
    return kFields.Bad("servo_bandwidth_hz", servo_bandwidth_hz,
                       "must be in (0, servo_rate_hz / 20] Hz");
  }
  if (!(std::isfinite(observer_bandwidth_hz) && observer_bandwidth_hz >= servo_bandwidth_hz &&
        observer_bandwidth_hz <= servo_rate_hz / 4.0)) {
    return kFields.Bad("observer_bandwidth_hz", observer_bandwidth_hz,
                       "must be in [servo_bandwidth_hz, servo_rate_hz / 4] Hz");
  }
  if (!(std::isfinite(catch_up_brake_fraction) && catch_up_brake_fraction > 0.0 &&
        catch_up_brake_fraction <= 1.0)) {
    return kFields.Bad("catch_up_brake_fraction", catch_up_brake_fraction, "must be in (0, 1]");
  }
  if (!(std::isfinite(move_done_delay_ms) && move_done_delay_ms >= 0.0 &&
        move_done_delay_ms <= 60000.0)) {
    return kFields.Bad("move_done_delay_ms", move_done_delay_ms, "must be in [0, 60000] ms");
  }
  if (!(std::isfinite(ras_delay_ms) && ras_delay_ms >= 0.0 &&
        ras_delay_ms <= planner::kMaxRasDelayMs)) {
    return kFields.Bad("ras_delay_ms", ras_delay_ms, "must be in [0, 60] ms");
  }
  if (!(std::isfinite(move_done_verify_ms) && move_done_verify_ms >= 0.0 &&
        move_done_verify_ms <= planner::kMaxMoveDoneVerifyMs)) {
    return kFields.Bad("move_done_verify_ms", move_done_verify_ms, "must be in [0, 1000] ms");
  }
  if (!(std::isfinite(in_range_window_counts) && in_range_window_counts >= 1.0 &&
        in_range_window_counts <= planner::kMaxInRangeWindowCounts)) {
    return kFields.Bad("in_range_window_counts", in_range_window_counts,
                       "must be in [1, 100000] counts");
  }
  if (!(std::isfinite(in_position_window_counts) && in_position_window_counts > 0.0)) {
    return kFields.Bad("in_position_window_counts", in_position_window_counts,
                       "must be > 0 counts");
  }
  if (!(std::isfinite(in_position_speed_rpm) && in_position_speed_rpm > 0.0)) {
    return kFields.Bad("in_position_speed_rpm", in_position_speed_rpm, "must be > 0 rpm");
  }
  if (!(std::isfinite(tracking_limit_counts) && tracking_limit_counts > 0.0)) {
    return kFields.Bad("tracking_limit_counts", tracking_limit_counts, "must be > 0 counts");
  }
  if (!(host_watchdog_ms == 0.0 || (std::isfinite(host_watchdog_ms) && host_watchdog_ms >= 20.0 &&
                                    host_watchdog_ms <= 60000.0))) {
    return kFields.Bad("host_watchdog_ms", host_watchdog_ms,
                       "must be 0 (off) or in [20, 60000] ms");
  }
  if (!(std::isfinite(stop_decel_rpm_s) && stop_decel_rpm_s > 0.0)) {
    return kFields.Bad("stop_decel_rpm_s", stop_decel_rpm_s, "must be > 0 rpm/s");
  }
  if (!(std::isfinite(travel_margin_m) && travel_margin_m >= 0.0)) {
    return kFields.Bad("travel_margin_m", travel_margin_m, "must be >= 0 m");
  }
  if (!(std::isfinite(max_vel_limit_rpm) && max_vel_limit_rpm >= 0.0 &&
        max_vel_limit_rpm <= stage.motor.max_speed_rpm)) {
    return kFields.Bad("max_vel_limit_rpm", max_vel_limit_rpm,
                       "must be in [0, the motor's max_speed_rpm] rpm (0 = that speed)");
  }
  if (!(std::isfinite(max_acc_limit_rpm_s) && max_acc_limit_rpm_s >= 0.0)) {
    return kFields.Bad("max_acc_limit_rpm_s", max_acc_limit_rpm_s,
                       "must be >= 0 rpm/s (0 = default)");
  }
  SHUTTLE_RETURN_IF_ERROR(CheckFaultTime("faults.lost_link_after_s", faults.lost_link_after_s));
  SHUTTLE_RETURN_IF_ERROR(CheckFaultTime("faults.e_stop_after_s", faults.e_stop_after_s));
  SHUTTLE_RETURN_IF_ERROR(
      CheckFaultTime("faults.tracking_shutdown_after_s", faults.tracking_shutdown_after_s));
  if (!(std::isfinite(faults.extra_coulomb_n_m) && faults.extra_coulomb_n_m >= 0.0)) {
    return kFields.Bad("faults.extra_coulomb_n_m", faults.extra_coulomb_n_m, "must be >= 0 N m");
  }
  if (!(std::isfinite(faults.extra_viscous_n_m_s_per_rad) &&
        faults.extra_viscous_n_m_s_per_rad >= 0.0)) {
    return kFields.Bad("faults.extra_viscous_n_m_s_per_rad", faults.extra_viscous_n_m_s_per_rad,
                       "must be >= 0 N m s/rad");
  }
  if (!(std::isfinite(faults.wear_coulomb_n_m_per_1000_cycles) &&
        faults.wear_coulomb_n_m_per_1000_cycles >= 0.0 &&
        faults.wear_coulomb_n_m_per_1000_cycles <= 10.0)) {
    return kFields.Bad("faults.wear_coulomb_n_m_per_1000_cycles",
                       faults.wear_coulomb_n_m_per_1000_cycles, "must be in [0, 10] N m");
  }
  if (!(std::isfinite(faults.wear_viscous_n_m_s_per_rad_per_1000_cycles) &&
        faults.wear_viscous_n_m_s_per_rad_per_1000_cycles >= 0.0 &&
        faults.wear_viscous_n_m_s_per_rad_per_1000_cycles <= 1.0)) {
    return kFields.Bad("faults.wear_viscous_n_m_s_per_rad_per_1000_cycles",
                       faults.wear_viscous_n_m_s_per_rad_per_1000_cycles,
                       "must be in [0, 1] N m s/rad");
  }
  if (!(std::isfinite(faults.extra_inertia_kg_m2) && faults.extra_inertia_kg_m2 >= 0.0 &&
        faults.extra_inertia_kg_m2 <= 1e3)) {
    return kFields.Bad("faults.extra_inertia_kg_m2", faults.extra_inertia_kg_m2,
                       "must be in [0, 1000] kg m^2");
  }
  if (!(std::isfinite(faults.position_noise_counts) && faults.position_noise_counts >= 0.0)) {
    return kFields.Bad("faults.position_noise_counts", faults.position_noise_counts,
                       "must be >= 0 counts");
  }
  return absl::OkStatus();
}

const char* ClockModeName(ClockMode mode) {
  switch (mode) {
    case ClockMode::kRealTime:
      return "real-time";
    case ClockMode::kAccelerated:
      return "accelerated";
  }
  return "unknown";
}

}  // namespace shuttle::hal::virtual_stage
