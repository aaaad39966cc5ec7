// The conversion layer's map from the planner's and HAL's field names (their
// C++ struct paths) to the wire's (the proto field paths of the request), so
// a BadRequest names a field that exists in the request a client sent.
#pragma once

#include <string>

namespace shuttle::server {

// Rewrites a C++ field path into the request's wire path, e.g.
// "stage.load_mass_kg" -> "stage.load_kg", "stage.motor.peak.points[1]" ->
// "stage.motor.peak[1]", "fixed_rate.profile.ramp_fraction" ->
// "fixed_rate.ramp_fraction". A path that is already a wire path is kept.
std::string WireFieldPath(const std::string& cpp_path);

}  // namespace shuttle::server
