// A Sweep as the service runs it, for tests and fuzzers that hold a
// request: its grid from the wire, the use case, its points onto the wire.
#pragma once

#include <atomic>
#include <functional>

#include "absl/status/status.h"
#include "shuttle/server/plan/sweep.h"
#include "shuttle/server/service/sweep_stream.h"
#include "shuttle/server/wire/sweep_wire.h"

namespace shuttle::testing {

inline absl::Status SweepOnWire(server::ServiceContext& context, const v1::SweepRequest& request,
                                const std::function<bool(const v1::SweepEvent&)>& send,
                                const std::atomic<int>& stop_cause) {
  absl::StatusOr<server::SweepCall> call =
      server::SweepCallFromWire(request, context.catalog, server::DefaultStageName(context));
  if (!call.ok()) return call.status();
  server::SweepStream stream(send, call->total_points(), request.per_point_events(),
                             server::SweepBatchBytes(request), call->execute);
  return server::RunSweep(context, *call, server::StopSnapshot(), stream, stop_cause);
}

}  // namespace shuttle::testing
