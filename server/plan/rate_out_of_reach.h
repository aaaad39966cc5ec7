// The refusal of a rate the motor cannot reach, as the core makes it: an
// OUT_OF_RANGE field error with what is reachable beside it, carried as a
// status payload of its own (the service puts it on the wire as a
// shuttle.v1.RateOutOfReach detail).
#pragma once

#include <optional>
#include <string>

#include "absl/status/status.h"

namespace shuttle::server {

struct RateOutOfReach {
  std::string field;                  // the request field refused, e.g. "fixed_rate.cycle_hz"
  double requested_cycle_hz = 0.0;    // [Hz]
  double stroke_m = 0.0;              // [m]
  double max_cycle_hz_at_stroke = 0.0;  // [Hz] what settings reach at that stroke
  double max_stroke_m_at_rate = 0.0;    // [m] the longest stroke that keeps the rate
  std::string reason;
};

// OUT_OF_RANGE naming `reach.field`, with `reach` as a payload.
absl::Status RateOutOfReachError(const RateOutOfReach& reach);

// The payload RateOutOfReachError attached, if `status` has one.
std::optional<RateOutOfReach> RateOutOfReachOf(const absl::Status& status);

// Replaces (or adds) `status`'s RateOutOfReach payload with `reach`, its
// message left as it is (e.g. the field re-rooted at another request).
void SetRateOutOfReach(const RateOutOfReach& reach, absl::Status& status);

}  // namespace shuttle::server
