// The virtual stage as a registered backend ("virtual"): its config section
// (every VirtualAxisConfig field under `virtual:`, `faults:` below it) and
// its axes.
#pragma once

#include "shuttle/hal/backend.h"
#include "shuttle/hal/virtual/virtual_config.h"

namespace shuttle::hal::virtual_stage {

// A parsed `virtual:` section.
class VirtualBackendConfig final : public BackendConfig {
 public:
  explicit VirtualBackendConfig(VirtualAxisConfig config) : config_(std::move(config)) {}
  double telemetry_rate_hz() const override { return config_.telemetry_rate_hz; }
  const VirtualAxisConfig& config() const { return config_; }

 private:
  VirtualAxisConfig config_;
};

// Reads a `virtual:` section (null: the defaults) into a config.
absl::StatusOr<VirtualAxisConfig> ParseVirtualSection(ConfigSection* section);

const hal::Backend& Backend();

}  // namespace shuttle::hal::virtual_stage
