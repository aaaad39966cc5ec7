// The motor's encoder: the true angle read as whole counts (counts/rev of
// the motor model), optionally with Gaussian noise added before the
// quantisation. Deterministic for a given seed; no allocation per reading.
#pragma once

#include <cstdint>
#include <random>

namespace shuttle::hal::virtual_stage {

class Encoder {
 public:
  // `counts_per_rev` [counts/rev] > 0; `noise_counts` [counts] >= 0 standard
  // deviation; `seed` of the noise.
  Encoder(double counts_per_rev, double noise_counts, uint64_t seed);

  // Returns the reading [counts] of the motor angle `angle_rad` [rad].
  int64_t Read(double angle_rad);

  // Converts counts [counts] to a motor angle [rad] and back.
  double CountsToRad(double counts) const { return counts * rad_per_count_; }
  double RadToCounts(double angle_rad) const { return angle_rad / rad_per_count_; }

 private:
  double rad_per_count_;
  double noise_counts_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
};

}  // namespace shuttle::hal::virtual_stage
