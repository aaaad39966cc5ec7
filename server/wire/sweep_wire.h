// A Sweep on the wire and in the core: the request's grid, checked field by
// field, into a SweepCall (its stages and run records described in the
// request's terms), and each core point into its SweepPoint message.
// Conversions only.
#pragma once

#include <string>

#include "absl/status/statusor.h"
#include "shuttle/server/config/catalog.h"
#include "shuttle/server/plan/sweep_types.h"
#include "shuttle/v1/sweep.pb.h"

namespace shuttle::server {

// Errors name the request field (strokes_m, stroke_range, motors[i],
// cycle_hz, cycles, loads_kg[i], batch_bytes, options...). `catalog` must
// outlive the call's stage function; `default_stage` names the stage a
// request without stage_name plans on.
absl::StatusOr<SweepCall> SweepCallFromWire(const v1::SweepRequest& request,
                                            const Catalog& catalog,
                                            const std::string& default_stage);

// The batch size of a request's events [bytes]: 0 = 65536.
size_t SweepBatchBytes(const v1::SweepRequest& request);

// Moves the point's text into `out`.
void ToWire(SweepPoint&& point, v1::SweepPoint& out);

}  // namespace shuttle::server
