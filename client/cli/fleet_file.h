// A fleet file: stages, each with its own target, axis and request, for
// `shuttlectl fleet run FILE` (YAML):
//
//   stages:
//     - name: rig-a            # optional label (default: the target)
//       target: 10.0.0.5:50051
//       axis: axis0            # optional: the server's first axis
//       stroke: 4cm            # one-way stroke
//       rate: max              # max (default) or a rate, e.g. 2hz
//       cycles: 1000
//       load: 2kg              # optional, on the platform
//       dwell: 5ms             # optional
//       duty: continuous       # optional, max rate: or a run's length, e.g. 2h
//       allow_shorter_stroke: false  # optional, fixed rate
//       detach: true           # optional: the server owns the run (`fleet status FILE`)
//       stop_if_rate_drift: 5%  # optional limits, as execute's --stop-if-* and
//       drift_baseline: 100     #   --max-duration flags: stop_if_following_error,
//       max_duration: 72h       #   stop_if_peak_torque
//
// Values take the units of the matching shuttlectl flags (--stroke, ...);
// errors name the stage and key, and an unknown key lists the valid ones.
#pragma once

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "cli/requests.h"

namespace shuttle::cli {

struct FleetStage {
  std::string name;    // label: `name`, else the target
  std::string target;  // host:port
  ExecuteFlags flags;  // the stage's request as flags (units parsed later)
};

// Parses a fleet file's YAML text; at least one stage.
absl::StatusOr<std::vector<FleetStage>> ParseFleetStages(absl::string_view yaml);

}  // namespace shuttle::cli
