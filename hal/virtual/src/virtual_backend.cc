// The virtual backend's config section and its factory.
#include "shuttle/hal/virtual/virtual_backend.h"

#include "absl/strings/str_cat.h"
#include "shuttle/base/status_macros.h"
#include "shuttle/hal/virtual/virtual_axis.h"

namespace shuttle::hal::virtual_stage {
namespace {

absl::Status ParseFaults(ConfigSection& s, VirtualFaults& f) {
  SHUTTLE_RETURN_IF_ERROR(s.Read("lost_link_after_s", f.lost_link_after_s));
  SHUTTLE_RETURN_IF_ERROR(s.Read("e_stop_after_s", f.e_stop_after_s));
  SHUTTLE_RETURN_IF_ERROR(s.Read("tracking_shutdown_after_s", f.tracking_shutdown_after_s));
  SHUTTLE_RETURN_IF_ERROR(s.Read("extra_coulomb_n_m", f.extra_coulomb_n_m));
  SHUTTLE_RETURN_IF_ERROR(s.Read("extra_viscous_n_m_s_per_rad", f.extra_viscous_n_m_s_per_rad));
  SHUTTLE_RETURN_IF_ERROR(s.Read("extra_inertia_kg_m2", f.extra_inertia_kg_m2));
  SHUTTLE_RETURN_IF_ERROR(
      s.Read("wear_coulomb_n_m_per_1000_cycles", f.wear_coulomb_n_m_per_1000_cycles));
  SHUTTLE_RETURN_IF_ERROR(s.Read("wear_viscous_n_m_s_per_rad_per_1000_cycles",
                                 f.wear_viscous_n_m_s_per_rad_per_1000_cycles));
  SHUTTLE_RETURN_IF_ERROR(s.Read("position_noise_counts", f.position_noise_counts));
  SHUTTLE_RETURN_IF_ERROR(s.Read("seed", f.seed));
  return s.CheckNoUnknownKeys();
}

absl::StatusOr<ClockMode> ClockOf(const std::string& text, const std::string& path) {
  if (text == "realtime") return ClockMode::kRealTime;
  if (text == "accelerated") return ClockMode::kAccelerated;
  return absl::InvalidArgumentError(
      absl::StrCat("config: ", path, ": '", text, "' is not one of realtime, accelerated"));
}

}  // namespace

absl::StatusOr<VirtualAxisConfig> ParseVirtualSection(ConfigSection* section) {
  VirtualAxisConfig c;
  if (section == nullptr) return c;
  ConfigSection& s = *section;
  std::string clock = "realtime";
  SHUTTLE_RETURN_IF_ERROR(s.Read("clock", clock));
  SHUTTLE_ASSIGN_OR_RETURN(c.clock, ClockOf(clock, s.Path("clock")));
  SHUTTLE_RETURN_IF_ERROR(s.Read("servo_rate_hz", c.servo_rate_hz));
  SHUTTLE_RETURN_IF_ERROR(s.Read("telemetry_rate_hz", c.telemetry_rate_hz));
  uint64_t buffer_samples = c.telemetry_buffer_samples;
  SHUTTLE_RETURN_IF_ERROR(s.Read("telemetry_buffer_samples", buffer_samples));
  c.telemetry_buffer_samples = static_cast<size_t>(buffer_samples);
  SHUTTLE_RETURN_IF_ERROR(s.Read("servo_bandwidth_hz", c.servo_bandwidth_hz));
  SHUTTLE_RETURN_IF_ERROR(s.Read("observer_bandwidth_hz", c.observer_bandwidth_hz));
  SHUTTLE_RETURN_IF_ERROR(s.Read("catch_up_brake_fraction", c.catch_up_brake_fraction));
  SHUTTLE_RETURN_IF_ERROR(s.Read("time_optimal_catch_up", c.time_optimal_catch_up));
  SHUTTLE_RETURN_IF_ERROR(s.Read("servo_tuned_to_plant", c.servo_tuned_to_plant));
  SHUTTLE_RETURN_IF_ERROR(s.Read("move_done_delay_ms", c.move_done_delay_ms));
  SHUTTLE_RETURN_IF_ERROR(s.Read("ras_delay_ms", c.ras_delay_ms));
  SHUTTLE_RETURN_IF_ERROR(s.Read("move_done_verify_ms", c.move_done_verify_ms));
  SHUTTLE_RETURN_IF_ERROR(s.Read("in_range_window_counts", c.in_range_window_counts));
  SHUTTLE_RETURN_IF_ERROR(s.Read("in_position_window_counts", c.in_position_window_counts));
  SHUTTLE_RETURN_IF_ERROR(s.Read("in_position_speed_rpm", c.in_position_speed_rpm));
  SHUTTLE_RETURN_IF_ERROR(s.Read("tracking_limit_counts", c.tracking_limit_counts));
  SHUTTLE_RETURN_IF_ERROR(s.Read("stop_decel_rpm_s", c.stop_decel_rpm_s));
  SHUTTLE_RETURN_IF_ERROR(s.Read("host_watchdog_ms", c.host_watchdog_ms));
  SHUTTLE_RETURN_IF_ERROR(s.Read("travel_margin_m", c.travel_margin_m));
  SHUTTLE_RETURN_IF_ERROR(s.Read("max_vel_limit_rpm", c.max_vel_limit_rpm));
  SHUTTLE_RETURN_IF_ERROR(s.Read("max_acc_limit_rpm_s", c.max_acc_limit_rpm_s));
  SHUTTLE_ASSIGN_OR_RETURN(std::unique_ptr<ConfigSection> faults, s.Child("faults"));
  if (faults != nullptr) SHUTTLE_RETURN_IF_ERROR(ParseFaults(*faults, c.faults));
  SHUTTLE_RETURN_IF_ERROR(s.CheckNoUnknownKeys());
  return c;
}

const hal::Backend& Backend() {
  static const hal::Backend* const backend = new hal::Backend{
      "virtual",
      [](ConfigSection* section) -> absl::StatusOr<std::unique_ptr<BackendConfig>> {
        SHUTTLE_ASSIGN_OR_RETURN(VirtualAxisConfig config, ParseVirtualSection(section));
        return std::make_unique<VirtualBackendConfig>(std::move(config));
      },
      [](const BackendConfig& parsed,
         const AxisSite& site) -> absl::StatusOr<std::unique_ptr<Axis>> {
        const auto* own = dynamic_cast<const VirtualBackendConfig*>(&parsed);
        if (own == nullptr) return absl::InternalError("virtual: not a virtual axis's config");
        VirtualAxisConfig config = own->config();
        config.axis_name = site.axis_name;
        config.stage = site.stage;
        if (site.clock.has_value()) {
          SHUTTLE_ASSIGN_OR_RETURN(config.clock, ClockOf(*site.clock, "--clock"));
        }
        SHUTTLE_ASSIGN_OR_RETURN(std::unique_ptr<VirtualAxis> axis, VirtualAxis::Create(config));
        return std::unique_ptr<Axis>(std::move(axis));
      }};
  return *backend;
}

}  // namespace shuttle::hal::virtual_stage
