// Least-squares fit of inertia, viscous and Coulomb friction from telemetry.
#include "shuttle/planner/identification.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "shuttle/base/field_error.h"
#include "shuttle/base/status_macros.h"
#include "shuttle/planner/units.h"

namespace shuttle::planner {
namespace {

// Fewest regression rows accepted (3 parameters, so at least 7 degrees of freedom).
constexpr int kMinRows = 10;
// Trimming passes at most (each drops the samples past outlier_sigma RMS).
constexpr int kTrimPasses = 3;
// Above this condition number of the column-scaled regressors the run does
// not tell the three terms apart.
constexpr double kMaxConditionNumber = 1e7;

absl::Status ValidateTelemetry(const Telemetry& t) {
  const size_t n = t.time_s.size();
  if (t.torque_n_m.size() != n || t.velocity.size() != n) {
    return absl::InvalidArgumentError(
        absl::StrCat("telemetry: ", n, " times, ", t.torque_n_m.size(), " torques and ",
                     t.velocity.size(), " velocities: the arrays must have one length"));
  }
  for (size_t i = 0; i < n; ++i) {
    if (!std::isfinite(t.time_s[i]) || (i > 0 && !(t.time_s[i] > t.time_s[i - 1]))) {
      return absl::InvalidArgumentError(absl::StrCat("telemetry.time_s[", i, "] = ", t.time_s[i],
                                                     ": times must be finite and increasing"));
    }
    if (!std::isfinite(t.torque_n_m[i]) || !std::isfinite(t.velocity[i])) {
      return absl::InvalidArgumentError(absl::StrCat("telemetry sample ", i, ": torque ",
                                                     t.torque_n_m[i], " and velocity ",
                                                     t.velocity[i], " must be finite"));
    }
  }
  return absl::OkStatus();
}

// Value and slope at t_i of the least-squares quadratic through the samples
// i - h .. i + h of (t, w).
struct LocalFit {
  double value;  // [rad/s]
  double slope;  // [rad/s^2]
};
LocalFit FitQuadratic(const std::vector<double>& t, const Eigen::Map<const Eigen::ArrayXd>& w,
                      int i, int h) {
  const double scale = t[i + h] - t[i - h];  // times scaled to O(1) for conditioning
  Eigen::Matrix3d normal = Eigen::Matrix3d::Zero();
  Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
  for (int j = i - h; j <= i + h; ++j) {
    const double x = (t[j] - t[i]) / scale;
    const Eigen::Vector3d row(1.0, x, x * x);
    normal += row * row.transpose();
    rhs += row * w[j];
  }
  const Eigen::Vector3d c = normal.ldlt().solve(rhs);
  return {c[0], c[1] / scale};
}

}  // namespace

double StudentT975(int dof) {
  static constexpr double kTable[] = {12.70620474, 4.30265273, 3.18244631, 2.77644511,
                                      2.57058184,  2.44691185, 2.36462425};
  if (dof < 1) dof = 1;
  if (dof <= 7) return kTable[dof - 1];
  // Abramowitz & Stegun 26.7.5 around the normal quantile.
  constexpr double z = 1.959963984540054;
  const double z2 = z * z, z3 = z2 * z, z5 = z3 * z2, z7 = z5 * z2, z9 = z7 * z2;
  const double n = dof;
  const double g1 = (z3 + z) / 4.0;
  const double g2 = (5.0 * z5 + 16.0 * z3 + 3.0 * z) / 96.0;
  const double g3 = (3.0 * z7 + 19.0 * z5 + 17.0 * z3 - 15.0 * z) / 384.0;
  const double g4 = (79.0 * z9 + 776.0 * z7 + 1482.0 * z5 - 1920.0 * z3 - 945.0 * z) / 92160.0;
  return z + g1 / n + g2 / (n * n) + g3 / (n * n * n) + g4 / (n * n * n * n);
}

absl::Status IdentificationOptions::Validate() const {
  if (velocity_unit == VelocityUnit::kMetresPerS &&
      !(std::isfinite(lead_m) && lead_m >= 1e-6 && lead_m <= 10.0)) {
    return base::InvalidField("lead_m", lead_m,
                              "must be in [1e-6, 10] m/rev with velocities in m/s");
  }
  if (half_window < 2 || half_window > 1000) {
    return base::InvalidField("half_window", half_window, "must be in [2, 1000] samples");
  }
  if (!(std::isfinite(min_speed_fraction) && min_speed_fraction >= 0.0 &&
        min_speed_fraction < 1.0)) {
    return base::InvalidField("min_speed_fraction", min_speed_fraction, "must be in [0, 1)");
  }
  if (!(std::isfinite(outlier_sigma) && (outlier_sigma == 0.0 ||
                                          (outlier_sigma >= 1.0 && outlier_sigma <= 100.0)))) {
    return base::InvalidField("outlier_sigma", outlier_sigma,
                              "must be 0 (no trimming) or in [1, 100]");
  }
  if (!(std::isfinite(min_speed_rad_s) && min_speed_rad_s >= 0.0)) {
    return base::InvalidField("min_speed_rad_s", min_speed_rad_s, "must be finite and >= 0");
  }
  return absl::OkStatus();
}

namespace {

// The regression row of smoothed sample k: torque = I*accel + b*speed +
// tau_c*sign(speed).
struct Row {
  double accel, speed, sign, torque;
};

// The least-squares sums over the rows in use: the 3x3 normal matrix A^T A,
// A^T y, and the count. With three parameters they hold everything the fit
// needs, so no row-by-parameter matrix is ever built (a 2M-sample run holds
// its smoothed speed and acceleration, 32 MB, and nothing the size of A).
struct NormalSums {
  Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
  Eigen::Vector3d aty = Eigen::Vector3d::Zero();
  int rows = 0;
  void Add(const Row& r) {
    const Eigen::Vector3d a(r.accel, r.speed, r.sign);
    ata.noalias() += a * a.transpose();
    aty += a * r.torque;
    ++rows;
  }
};

// The parameters of the scaled problem (columns of unit norm, D = their
// norms): S = A D^-1, solve S^T S x = S^T y; beta = D^-1 x.
struct ScaledFit {
  Eigen::Vector3d norms;     // column norms of A
  Eigen::Matrix3d normal;    // S^T S
  Eigen::Vector3d beta;      // the parameters, unscaled
};

ScaledFit Solve(const NormalSums& sums) {
  ScaledFit fit;
  fit.norms = sums.ata.diagonal().cwiseSqrt();
  const Eigen::Vector3d inv = fit.norms.cwiseInverse();
  fit.normal = inv.asDiagonal() * sums.ata * inv.asDiagonal();
  const Eigen::Vector3d x = fit.normal.ldlt().solve(inv.asDiagonal() * sums.aty);
  fit.beta = x.cwiseProduct(inv);
  return fit;
}

double Residual(const Row& r, const Eigen::Vector3d& beta) {
  return r.torque - (beta[0] * r.accel + beta[1] * r.speed + beta[2] * r.sign);
}

}  // namespace

absl::StatusOr<IdentificationResult> IdentifyDrive(const Telemetry& telemetry,
                                                   const IdentificationOptions& options) {
  SHUTTLE_RETURN_IF_ERROR(options.Validate());
  SHUTTLE_RETURN_IF_ERROR(ValidateTelemetry(telemetry));
  const int n = static_cast<int>(telemetry.time_s.size());
  const int h = options.half_window;
  if (n < 2 * h + 1 + kMinRows) {
    return absl::InvalidArgumentError(absl::StrCat("telemetry: ", n, " samples, at least ",
                                                   2 * h + 1 + kMinRows,
                                                   " needed with half_window = ", h));
  }
  const double to_rad =
      options.velocity_unit == VelocityUnit::kMetresPerS ? kTwoPi / options.lead_m : 1.0;
  const Eigen::Map<const Eigen::ArrayXd> velocity(telemetry.velocity.data(), n);

  // Smoothed speed and its derivative at every sample with a full window
  // (the window's fit is linear in w, so the unit is applied after it).
  const int inner = n - 2 * h;
  Eigen::ArrayXd speed(inner), accel(inner);
  // The sampling step [s]: the median of up to 4096 steps spread over the
  // run. A window whose span is more than 1.5 times its samples' worth of
  // steps spans a gap, and is left out.
  std::vector<double> steps;
  const int stride = std::max(1, (n - 1) / 4096);
  for (int i = 1; i < n; i += stride) steps.push_back(telemetry.time_s[i] - telemetry.time_s[i - 1]);
  std::nth_element(steps.begin(), steps.begin() + steps.size() / 2, steps.end());
  const double max_window_span_s = 1.5 * 2 * h * steps[steps.size() / 2];
  std::vector<bool> across_gap(inner, false);
  constexpr int kSamplesPerCancelCheck = 1 << 15;
  const auto cancelled = [&] { return options.cancelled && options.cancelled(); };
  for (int i = h; i < n - h; ++i) {
    if ((i - h) % kSamplesPerCancelCheck == 0 && cancelled()) {
      return absl::CancelledError("identification: cancelled while smoothing");
    }
    if (telemetry.time_s[i + h] - telemetry.time_s[i - h] > max_window_span_s) {
      across_gap[i - h] = true;
      speed[i - h] = 0.0;
      accel[i - h] = 0.0;
      continue;
    }
    const LocalFit fit = FitQuadratic(telemetry.time_s, velocity, i, h);
    speed[i - h] = fit.value * to_rad;
    accel[i - h] = fit.slope * to_rad;
  }
  const auto row = [&](int k) {
    return Row{accel[k], speed[k], speed[k] > 0.0 ? 1.0 : -1.0, telemetry.torque_n_m[k + h]};
  };
  IdentificationResult result;
  result.speed_threshold_rad_s =
      std::max(options.min_speed_rad_s, options.min_speed_fraction * speed.abs().maxCoeff());
  // in_use[k]: sample k is a row of the regression.
  std::vector<bool> in_use(inner, false);
  int m = 0;
  for (int k = 0; k < inner; ++k) {
    if (across_gap[k]) {
      ++result.samples_across_gaps;
    } else if (std::fabs(speed[k]) >= result.speed_threshold_rad_s && speed[k] != 0.0) {
      in_use[k] = true;
      ++m;
    } else {
      ++result.samples_below_speed;
    }
  }
  if (m < kMinRows) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "telemetry: only %d samples at or above the speed threshold of %.4g rad/s, at least %d "
        "needed",
        m, result.speed_threshold_rad_s, kMinRows));
  }
  const auto sums_in_use = [&] {
    NormalSums sums;
    for (int k = 0; k < inner; ++k) {
      if (in_use[k]) sums.Add(row(k));
    }
    return sums;
  };
  NormalSums sums = sums_in_use();
  // Scale columns to unit norm so the conditioning reflects excitation, not units.
  if (!(sums.ata.diagonal().minCoeff() > 0.0)) {
    return absl::FailedPreconditionError(
        "telemetry: the acceleration is zero at every usable sample, so the inertia cannot be "
        "told apart; run a motion that accelerates");
  }
  // The column scale stays that of the untrimmed rows, as the fit reports it.
  const Eigen::Vector3d norms = sums.ata.diagonal().cwiseSqrt();
  // Trimmed least squares: samples whose residual exceeds outlier_sigma
  // times the RMS (the instants where the torque switches faster than the
  // smoothing window can follow) are dropped and the fit repeated.
  if (options.outlier_sigma > 0.0) {
    for (int pass = 0; pass < kTrimPasses; ++pass) {
      const Eigen::Vector3d beta = Solve(sums).beta;
      double rss = 0.0;
      for (int k = 0; k < inner; ++k) {
        if (in_use[k]) rss += std::pow(Residual(row(k), beta), 2);
      }
      const double limit = options.outlier_sigma * std::sqrt(rss / sums.rows);
      int kept = 0;
      for (int k = 0; k < inner; ++k) {
        if (in_use[k] && std::fabs(Residual(row(k), beta)) <= limit) ++kept;
      }
      if (kept == sums.rows || kept < kMinRows) break;
      result.samples_trimmed += sums.rows - kept;
      for (int k = 0; k < inner; ++k) {
        if (in_use[k] && !(std::fabs(Residual(row(k), beta)) <= limit)) in_use[k] = false;
      }
      sums = sums_in_use();
    }
  }
  if (cancelled()) return absl::CancelledError("identification: cancelled before the fit");
  const int used = sums.rows;
  // The regressors scaled by the untrimmed rows' column norms.
  const Eigen::Vector3d inv = norms.cwiseInverse();
  const Eigen::Matrix3d scaled_normal = inv.asDiagonal() * sums.ata * inv.asDiagonal();
  // Singular values of S are the square roots of the eigenvalues of S^T S.
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(scaled_normal);
  const Eigen::Vector3d ev = eigen.eigenvalues().cwiseMax(0.0);  // ascending
  result.condition_number = std::sqrt(ev[2] / ev[0]);
  if (!(result.condition_number <= kMaxConditionNumber)) {
    return absl::FailedPreconditionError(absl::StrFormat(
        "telemetry: the regressors (acceleration, speed, sign of speed) are nearly collinear "
        "(condition number %.3g): the run does not excite the three terms apart",
        result.condition_number));
  }
  const Eigen::Vector3d x = scaled_normal.ldlt().solve(inv.asDiagonal() * sums.aty);
  const Eigen::Vector3d beta = x.cwiseProduct(inv);
  double y_sum = 0.0;
  for (int k = 0; k < inner; ++k) {
    if (in_use[k]) y_sum += row(k).torque;
  }
  const double y_mean = y_sum / used;
  double rss = 0.0, tss = 0.0;
  for (int k = 0; k < inner; ++k) {
    if (!in_use[k]) continue;
    const Row r = row(k);
    rss += std::pow(Residual(r, beta), 2);
    tss += std::pow(r.torque - y_mean, 2);
  }
  result.residual_rms_n_m = std::sqrt(rss / used);
  result.r_squared = tss > 0.0 ? 1.0 - rss / tss : (rss == 0.0 ? 1.0 : 0.0);
  result.samples_used = used;
  // Covariance sigma^2 (A^T A)^-1 = sigma^2 D^-1 (S^T S)^-1 D^-1 with S = A D^-1.
  const double sigma2 = rss / (used - 3);
  const Eigen::Matrix3d inv_normal = scaled_normal.inverse();
  const double t975 = StudentT975(used - 3);
  ParameterEstimate* estimates[] = {&result.inertia, &result.viscous, &result.coulomb};
  for (int p = 0; p < 3; ++p) {
    ParameterEstimate& e = *estimates[p];
    e.value = beta[p];
    e.std_error = std::sqrt(sigma2 * inv_normal(p, p)) / norms[p];
    e.ci95_low = e.value - t975 * e.std_error;
    e.ci95_high = e.value + t975 * e.std_error;
  }
  return result;
}

}  // namespace shuttle::planner
