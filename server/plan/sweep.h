// Sweep: the rate-versus-stroke grid, point by point, plan-only or executed.
#pragma once

#include <atomic>
#include <functional>
#include <string>

#include "grpcpp/support/status.h"
#include "shuttle/server/service_context.h"
#include "shuttle/v1/sweep.pb.h"

namespace shuttle::server {

// Bounds on a sweep, so no request asks for unbounded work.
inline constexpr int kMaxSweepAxisValues = 100000;   // per list or range
inline constexpr int64_t kMaxSweepPoints = 1000000;  // in the whole grid
inline constexpr size_t kMaxNameBytes = 256;           // a motor, stage or axis name

// Streams every point of the grid through `send` in a deterministic order
// (motors, loads, profiles, strokes innermost), in batches (or one per event
// when the request asks for it). Plan-only points are planned in chunks on
// the request pool and this thread, a bounded window of chunks ahead of the
// stream; executed points run one by one. A failing point carries its error
// and the sweep goes on.
// `stops_at_arrival`: a Stop on the axis after the sweep arrived ends it
// before its next point moves.
grpc::Status RunSweep(ServiceContext& context, const v1::SweepRequest& request,
                      const StopSnapshot& stops_at_arrival,
                      const std::function<bool(const v1::SweepEvent&)>& send,
                      const std::atomic<int>& stop_cause);

}  // namespace shuttle::server
