// A Calibrate as the service runs it, for tests and fuzzers that hold a
// request: its call from the wire, the use case, its result onto the wire.
#pragma once

#include "absl/status/statusor.h"
#include "shuttle/server/plan/calibrate.h"
#include "shuttle/server/wire/calibrate_wire.h"

namespace shuttle::testing {

inline absl::StatusOr<v1::CalibrateResponse> CalibrateOnWire(server::ServiceContext& context,
                                                             const v1::CalibrateRequest& request) {
  absl::StatusOr<server::CalibrateCall> call = server::CalibrateCallFromWire(
      request, context.catalog, server::DefaultStageName(context));
  if (!call.ok()) return call.status();
  absl::StatusOr<server::CalibrateResult> result = server::RunCalibrate(context, *call);
  if (!result.ok()) return result.status();
  v1::CalibrateResponse out;
  server::ToWire(*result, out);
  return out;
}

}  // namespace shuttle::testing
