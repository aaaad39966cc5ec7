// The conversion layer's map from the planner's and HAL's field paths (their
// C++ struct paths, in the payload of a base::FieldError) to the wire's (the
// proto field paths of the request), so a BadRequest names a field that
// exists in the request a client sent. Nothing here reads a message.
#pragma once

#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/string_view.h"
#include "absl/types/span.h"

namespace shuttle::server {

// Spells a request-rooted C++ field path as the wire does, e.g.
// "stage.load_mass_kg" -> "stage.load_kg", "stage.motor.peak.points[1]" ->
// "stage.motor.peak[1]". A path that is already a wire path is kept.
std::string WireFieldPath(const std::string& cpp_path);

// Where the fields of a core struct came from in a request: a C++ path
// prefix (whole segments; "" matches every path) and the request path that
// replaces it ("" drops it).
struct FieldOrigin {
  absl::string_view cpp;
  absl::string_view wire;
};

// `status` with its field error's path re-rooted at the request: the origin
// with the longest matching C++ prefix replaces that prefix. A status with
// no field error, or no matching origin, is returned as it is.
absl::Status FromRequest(const absl::Status& status, absl::Span<const FieldOrigin> origins);

// The origins of a Plan goal's planner call, e.g. goal "max_rate": the stage
// and the options as PlanRequest holds them (the planner's options, drive
// timing and torque level all sit flat in PlanOptions), the goal's own
// fields in the goal's message.
std::vector<FieldOrigin> PlanGoalOrigins(absl::string_view goal);

// FromRequest(status, PlanGoalOrigins(goal) and `extra`): `extra` for a
// goal that holds a planner struct flat (e.g. {"profile", "fixed_rate"}).
absl::Status AtGoal(const absl::Status& status, absl::string_view goal,
                    absl::Span<const FieldOrigin> extra = {});

}  // namespace shuttle::server
