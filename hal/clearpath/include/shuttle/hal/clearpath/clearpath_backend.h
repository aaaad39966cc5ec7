// The ClearPath-SC drive as a registered backend ("clearpath"): its config
// section (`clearpath:` in an axis entry) and its axes, opened through
// sFoundation (UNIMPLEMENTED in a build without the SDK).
#pragma once

#include "shuttle/hal/backend.h"
#include "shuttle/hal/clearpath/clearpath_config.h"

namespace shuttle::hal::clearpath {

// A parsed `clearpath:` section.
class ClearPathBackendConfig final : public BackendConfig {
 public:
  explicit ClearPathBackendConfig(ClearPathAxisConfig config) : config_(std::move(config)) {}
  double telemetry_rate_hz() const override { return config_.telemetry_rate_hz; }
  const ClearPathAxisConfig& config() const { return config_; }

 private:
  ClearPathAxisConfig config_;
};

// Reads a `clearpath:` section (null: the defaults) into a config. The lead
// and the travel are the stage's: set here, they are an error saying so.
absl::StatusOr<ClearPathAxisConfig> ParseClearPathSection(ConfigSection* section);

const hal::Backend& Backend();

}  // namespace shuttle::hal::clearpath
