// Builds the axes a config asks for, each on its backend.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "absl/status/statusor.h"
#include "shuttle/server/motion/axis_registry.h"
#include "shuttle/server/config/catalog.h"
#include "shuttle/server/config/config.h"

namespace shuttle::server {

// The axis of one config entry, with its resolved stage model, opened by
// its backend (hal/backends.h). `clock`: shuttled's --clock, for the
// backends that have a clock of their own.
absl::StatusOr<std::unique_ptr<AxisEntry>> MakeAxis(const AxisConfig& config,
                                                    const Catalog& catalog,
                                                    std::optional<std::string> clock = std::nullopt);

}  // namespace shuttle::server
