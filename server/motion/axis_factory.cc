// Backend selection: the virtual physics stage or a ClearPath-SC drive.
#include "shuttle/server/motion/axis_factory.h"

#include "absl/strings/str_cat.h"
#include "shuttle/base/status_macros.h"
#include "shuttle/hal/clearpath/clearpath_factory.h"
#include "shuttle/hal/virtual/virtual_axis.h"

namespace shuttle::server {

absl::StatusOr<std::unique_ptr<AxisEntry>> MakeAxis(const AxisConfig& config,
                                                    const Catalog& catalog) {
  auto entry = std::make_unique<AxisEntry>();
  entry->name = config.name;
  entry->backend = AxisBackendName(config.backend);
  SHUTTLE_ASSIGN_OR_RETURN(entry->stage, catalog.Stage(config.stage));
  if (config.load_kg.has_value()) entry->stage.load_mass_kg = *config.load_kg;
  if (absl::Status s = entry->stage.Validate(); !s.ok()) {
    return absl::InvalidArgumentError(absl::StrCat("config: axis '", config.name, "': ", s.message()));
  }
  if (config.backend == AxisBackend::kVirtual) {
    hal::virtual_stage::VirtualAxisConfig vc = config.virtual_config;
    vc.stage = entry->stage;
    entry->default_telemetry_hz = vc.telemetry_rate_hz;
    SHUTTLE_ASSIGN_OR_RETURN(entry->axis, hal::virtual_stage::VirtualAxis::Create(vc));
  } else {
    hal::clearpath::ClearPathAxisConfig cc = config.clearpath_config;
    // The stage model is the one source of the lead and the travel: the
    // drive's counts become metres with the lead the planner plans with.
    cc.lead_m = entry->stage.screw.lead_m;
    cc.travel_m = entry->stage.travel_m;
    entry->default_telemetry_hz = cc.telemetry_rate_hz;
    SHUTTLE_ASSIGN_OR_RETURN(entry->axis, hal::clearpath::OpenClearPathAxis(cc));
  }
  return entry;
}

}  // namespace shuttle::server
