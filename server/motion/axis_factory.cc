// An axis opened by its backend, found by name in the HAL's list.
#include "shuttle/server/motion/axis_factory.h"

#include "absl/strings/str_cat.h"
#include "shuttle/base/status_macros.h"
#include "shuttle/hal/backends.h"

namespace shuttle::server {

absl::StatusOr<std::unique_ptr<AxisEntry>> MakeAxis(const AxisConfig& config,
                                                    const Catalog& catalog,
                                                    std::optional<std::string> clock) {
  auto entry = std::make_unique<AxisEntry>();
  entry->name = config.name;
  entry->backend = config.backend;
  SHUTTLE_ASSIGN_OR_RETURN(entry->stage, catalog.Stage(config.stage));
  if (config.load_kg.has_value()) entry->stage.load_mass_kg = *config.load_kg;
  if (absl::Status s = entry->stage.Validate(); !s.ok()) {
    return absl::InvalidArgumentError(absl::StrCat("config: axis '", config.name, "': ", s.message()));
  }
  const hal::Backend* backend = hal::FindBackend(config.backend);
  if (backend == nullptr || config.backend_config == nullptr) {
    return absl::InvalidArgumentError(absl::StrCat("config: axis '", config.name, "': backend '",
                                                   config.backend, "' is not one of ",
                                                   hal::BackendNames()));
  }
  entry->default_telemetry_hz = config.backend_config->telemetry_rate_hz();
  const hal::AxisSite site{config.name, config.stage, entry->stage, std::move(clock)};
  SHUTTLE_ASSIGN_OR_RETURN(entry->axis, backend->open_axis(*config.backend_config, site));
  return entry;
}

}  // namespace shuttle::server
