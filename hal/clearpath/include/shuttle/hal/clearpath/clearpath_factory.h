// Opens a ClearPath-SC axis on real hardware through Teknic's sFoundation.
//
// Built with -DSHUTTLE_WITH_SFOUNDATION=ON (and SFOUNDATION_ROOT), it finds
// the SC4-HUB ports, opens them once per process, picks the port and node
// of the config and returns a ClearPathAxis over the sFoundation adapter.
// Built without the SDK, it returns UNIMPLEMENTED.
#pragma once

#include <memory>

#include "absl/status/statusor.h"
#include "shuttle/hal/axis.h"
#include "shuttle/hal/clearpath/clearpath_config.h"

namespace shuttle::hal::clearpath {

// Returns whether this build has the sFoundation adapter.
bool HaveSFoundation();

// Opens the axis `config` describes. Errors: INVALID_ARGUMENT (bad config),
// UNIMPLEMENTED (no sFoundation in this build), UNAVAILABLE (no hub, port
// failure, no answer), NOT_FOUND (no such port or node), FAILED_PRECONDITION
// (ClearView holds full access, resolution mismatch).
absl::StatusOr<std::unique_ptr<Axis>> OpenClearPathAxis(const ClearPathAxisConfig& config);

}  // namespace shuttle::hal::clearpath
