// Encoder quantisation and noise.
#include "shuttle/hal/virtual/encoder.h"

#include <cmath>

#include "shuttle/planner/units.h"

namespace shuttle::hal::virtual_stage {

Encoder::Encoder(double counts_per_rev, double noise_counts, uint64_t seed)
    : rad_per_count_(planner::kTwoPi / counts_per_rev), noise_counts_(noise_counts), rng_(seed) {}

int64_t Encoder::Read(double angle_rad) {
  double counts = angle_rad / rad_per_count_;
  if (noise_counts_ > 0.0) counts += noise_counts_ * normal_(rng_);
  return static_cast<int64_t>(std::floor(counts + 0.5));
}

}  // namespace shuttle::hal::virtual_stage
