// A bracketed scalar root solver (Brent's method).
#pragma once

#include "absl/functional/function_ref.h"
#include "absl/status/statusor.h"

namespace shuttle::planner {

// Returns x in [lo, hi] with f(x) = 0, given f(lo) and f(hi) of opposite
// signs (or one of them zero). Stops when the bracket is narrower than
// abs_tol + rel_tol * |x|. Fails if the ends do not bracket a root.
absl::StatusOr<double> SolveBracketed(absl::FunctionRef<double(double)> f, double lo, double hi,
                                      double rel_tol = 1e-13, double abs_tol = 0.0,
                                      int max_iterations = 200);

}  // namespace shuttle::planner
