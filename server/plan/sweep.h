// Sweep: the rate-versus-stroke grid, point by point, plan-only or executed.
#pragma once

#include <atomic>

#include "absl/status/status.h"
#include "shuttle/server/motion/axis_registry.h"
#include "shuttle/server/plan/sweep_types.h"
#include "shuttle/server/service_context.h"

namespace shuttle::server {

// Sends every point of the grid to `sink` in a deterministic order
// (motors, loads, profiles, strokes innermost). Plan-only points are
// planned in chunks on the request pool and this thread, a bounded window
// of chunks ahead of the sink; executed points run one by one, each as an
// Execute of its plan would (plan/execution_policy.h). A failing point
// carries its error and the sweep goes on; an executed point that does not
// complete ends it with the status its Execute would end with.
// `stops_at_arrival`: a Stop on the axis after the sweep arrived ends it
// before its next point moves. CANCELLED once the sink refuses a point or
// `stop_cause` is set.
absl::Status RunSweep(ServiceContext& context, const SweepCall& call,
                      const StopSnapshot& stops_at_arrival, SweepSink& sink,
                      const std::atomic<int>& stop_cause);

}  // namespace shuttle::server
