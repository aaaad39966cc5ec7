// Brent's method: inverse quadratic interpolation with bisection fallback.
#include "shuttle/planner/root_finding.h"

#include <cmath>
#include <utility>

#include "absl/strings/str_cat.h"

namespace shuttle::planner {

absl::StatusOr<double> SolveBracketed(absl::FunctionRef<double(double)> f, double lo, double hi,
                                      double rel_tol, double abs_tol, int max_iterations) {
  double a = lo, b = hi;
  double fa = f(a), fb = f(b);
  if (fa == 0.0) return a;
  if (fb == 0.0) return b;
  if (!(std::isfinite(fa) && std::isfinite(fb)) || (fa > 0.0) == (fb > 0.0)) {
    return absl::InternalError(absl::StrCat("root not bracketed on [", lo, ", ", hi,
                                            "]: f = ", fa, ", ", fb));
  }
  if (std::fabs(fa) < std::fabs(fb)) {
    std::swap(a, b);
    std::swap(fa, fb);
  }
  double c = a, fc = fa, d = b - a;
  bool bisected = true;
  for (int i = 0; i < max_iterations; ++i) {
    const double tol = abs_tol + rel_tol * std::fabs(b);
    if (fb == 0.0 || std::fabs(b - a) <= tol) return b;
    double s;
    if (fa != fc && fb != fc) {  // inverse quadratic interpolation
      s = a * fb * fc / ((fa - fb) * (fa - fc)) + b * fa * fc / ((fb - fa) * (fb - fc)) +
          c * fa * fb / ((fc - fa) * (fc - fb));
    } else {  // secant
      s = b - fb * (b - a) / (fb - fa);
    }
    const double m = 0.25 * (3.0 * a + b);
    const bool outside = !((s > m && s < b) || (s < m && s > b));
    if (outside || (bisected && std::fabs(s - b) >= 0.5 * std::fabs(b - c)) ||
        (!bisected && std::fabs(s - b) >= 0.5 * std::fabs(c - d)) ||
        (bisected && std::fabs(b - c) < tol) || (!bisected && std::fabs(c - d) < tol)) {
      s = 0.5 * (a + b);
      bisected = true;
    } else {
      bisected = false;
    }
    const double fs = f(s);
    d = c;
    c = b;
    fc = fb;
    if ((fa > 0.0) != (fs > 0.0)) {
      b = s;
      fb = fs;
    } else {
      a = s;
      fa = fs;
    }
    if (std::fabs(fa) < std::fabs(fb)) {
      std::swap(a, b);
      std::swap(fa, fb);
    }
  }
  return b;
}

}  // namespace shuttle::planner
