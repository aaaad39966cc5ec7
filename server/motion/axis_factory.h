// Builds the axes a config asks for, each on its backend.
#pragma once

#include <memory>

#include "absl/status/statusor.h"
#include "shuttle/server/motion/axis_registry.h"
#include "shuttle/server/config/catalog.h"
#include "shuttle/server/config/config.h"

namespace shuttle::server {

// The axis of one config entry, with its resolved stage model.
absl::StatusOr<std::unique_ptr<AxisEntry>> MakeAxis(const AxisConfig& config,
                                                    const Catalog& catalog);

}  // namespace shuttle::server
