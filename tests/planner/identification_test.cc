// Identification of inertia and friction: synthetic telemetry from a
// closed-form multi-sine motion with known parameters, with and without
// noise; units; excitation and input errors.
#include "shuttle/planner/identification.h"

#include <cmath>
#include <iostream>
#include <random>
#include <utility>

#include "absl/strings/str_format.h"
#include "gtest/gtest.h"
#include "shuttle/planner/max_trajectory.h"
#include "shuttle/planner/reference_stage.h"
#include "shuttle/planner/servo_planner.h"
#include "shuttle/planner/units.h"
#include "test_support.h"

namespace shuttle::planner {
namespace {

using testing::NearRelative;

struct TrueDrive {
  double inertia = 1.8e-4;  // [kg m^2]
  double viscous = 0.01;    // [N m s/rad]
  double coulomb = 0.05;    // [N m]
};

// A multi-sine speed [rad/s] (three incommensurate tones, peak ~250 rad/s)
// with its exact derivative, sampled at `rate_hz` for `duration_s`; torque
// from the model, plus Gaussian noise on torque and speed.
Telemetry MultiSine(const TrueDrive& d, double rate_hz, double duration_s, double torque_noise,
                    double speed_noise, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  constexpr double kAmp[] = {120.0, 80.0, 50.0};
  constexpr double kFreq[] = {0.7, 1.9, 3.1};  // [Hz]
  constexpr double kPhase[] = {0.0, 0.5, 1.3};
  Telemetry t;
  const int n = static_cast<int>(rate_hz * duration_s);
  for (int i = 0; i < n; ++i) {
    const double time = i / rate_hz;
    double w = 0.0, alpha = 0.0;
    for (int j = 0; j < 3; ++j) {
      const double wf = kTwoPi * kFreq[j];
      w += kAmp[j] * std::sin(wf * time + kPhase[j]);
      alpha += kAmp[j] * wf * std::cos(wf * time + kPhase[j]);
    }
    const double torque = d.inertia * alpha + d.viscous * w + d.coulomb * (w > 0 ? 1 : -1);
    t.time_s.push_back(time);
    t.torque_n_m.push_back(torque + torque_noise * gauss(rng));
    t.velocity.push_back(w + speed_noise * gauss(rng));
  }
  return t;
}

TEST(Identification, RecoversExactParametersWithoutNoise) {
  const TrueDrive d;
  const Telemetry t = MultiSine(d, 1000.0, 10.0, 0.0, 0.0, 1);
  IdentificationOptions options;
  options.half_window = 5;
  const auto fit = IdentifyDrive(t, options);
  ASSERT_TRUE(fit.ok()) << fit.status();
  // Only the quadratic fit's bias in alpha is left: relative
  // (w dt)^2 sum(j^4) / (6 sum(j^2)), 1.1e-3 for the 3.1 Hz tone at h = 5.
  EXPECT_TRUE(NearRelative(fit->inertia.value, d.inertia, 1.5e-3));
  EXPECT_TRUE(NearRelative(fit->viscous.value, d.viscous, 1e-4));
  EXPECT_TRUE(NearRelative(fit->coulomb.value, d.coulomb, 2e-3));
  EXPECT_GT(fit->r_squared, 1.0 - 1e-6);
  EXPECT_LT(fit->residual_rms_n_m, 1e-3);
  EXPECT_GT(fit->samples_below_speed, 0);
  EXPECT_EQ(fit->samples_used + fit->samples_below_speed, 10000 - 2 * 5);
}

// A sparse record keeps some stretches of a run, not all: the windows that
// span a gap between two kept stretches are left out, and the fit is the
// one of the stretches alone. Without that, a window across the gap fits
// one quadratic to two moments seconds apart and the fit is garbage.
TEST(Identification, WindowsAcrossAGapInTheSamplesAreLeftOut) {
  const TrueDrive d;
  const Telemetry whole = MultiSine(d, 1000.0, 10.0, 0.0, 0.0, 1);
  Telemetry sparse;
  for (size_t i = 0; i < whole.time_s.size(); ++i) {
    if (i >= 3000 && i < 7000) continue;  // 4 s missing
    sparse.time_s.push_back(whole.time_s[i]);
    sparse.torque_n_m.push_back(whole.torque_n_m[i]);
    sparse.velocity.push_back(whole.velocity[i]);
  }
  IdentificationOptions options;
  options.half_window = 5;
  const auto fit = IdentifyDrive(sparse, options);
  ASSERT_TRUE(fit.ok()) << fit.status();
  EXPECT_EQ(fit->samples_across_gaps, 2 * 5);  // the 10 centres whose window spans it
  EXPECT_TRUE(NearRelative(fit->inertia.value, d.inertia, 1.5e-3)) << fit->inertia.value;
  EXPECT_TRUE(NearRelative(fit->viscous.value, d.viscous, 1e-4)) << fit->viscous.value;
  EXPECT_TRUE(NearRelative(fit->coulomb.value, d.coulomb, 2e-3)) << fit->coulomb.value;
  EXPECT_EQ(fit->samples_used + fit->samples_below_speed + fit->samples_across_gaps,
            6000 - 2 * 5);
}

TEST(Identification, RecoversParametersFromNoisyTelemetryWithinItsIntervals) {
  // Torque noise 0.05 N m (1 % of peak), speed noise 0.2 rad/s, 1 kHz for
  // 10 s. A short window (h = 5) keeps the smoothing bias in alpha (7e-4 of
  // I) below the inertia's standard error, so the intervals can hold.
  const TrueDrive d;
  int inside[3] = {0, 0, 0}, runs = 0;
  for (uint64_t seed = 1; seed <= 40; ++seed) {
    const Telemetry t = MultiSine(d, 1000.0, 10.0, 0.05, 0.2, seed);
    IdentificationOptions options;
    options.half_window = 5;
    const auto fit = IdentifyDrive(t, options);
    ASSERT_TRUE(fit.ok()) << fit.status();
    // Stated tolerances: I within 1 %, b within 0.5 %, tau_c within 0.005 N m.
    EXPECT_TRUE(NearRelative(fit->inertia.value, d.inertia, 0.01)) << seed;
    EXPECT_TRUE(NearRelative(fit->viscous.value, d.viscous, 0.005)) << seed;
    EXPECT_NEAR(fit->coulomb.value, d.coulomb, 0.005) << seed;
    EXPECT_NEAR(fit->residual_rms_n_m, 0.05, 0.005) << seed;
    const std::pair<ParameterEstimate, double> pairs[] = {
        {fit->inertia, d.inertia}, {fit->viscous, d.viscous}, {fit->coulomb, d.coulomb}};
    for (int p = 0; p < 3; ++p) {
      const auto& [e, truth] = pairs[p];
      EXPECT_LT(e.ci95_low, e.value);
      EXPECT_GT(e.ci95_high, e.value);
      inside[p] += (e.ci95_low <= truth && truth <= e.ci95_high) ? 1 : 0;
    }
    ++runs;
    if (seed == 1) {
      std::cout << absl::StrFormat(
          "noisy fit: I %.5g +- %.2g (true %.5g), b %.5g +- %.2g (true %.5g), tau_c %.4g +- "
          "%.2g (true %.4g), residual %.4f N m, R^2 %.6f, %d samples, cond %.3g\n",
          fit->inertia.value, fit->inertia.std_error, d.inertia, fit->viscous.value,
          fit->viscous.std_error, d.viscous, fit->coulomb.value, fit->coulomb.std_error, d.coulomb,
          fit->residual_rms_n_m, fit->r_squared, fit->samples_used, fit->condition_number);
    }
  }
  // The 95 % intervals should hold the truth about 95 % of the time: at
  // least 32 of 40 (P(fewer) < 1e-3 for a true 95 % interval).
  std::cout << "95 % intervals held the truth (I, b, tau_c): " << inside[0] << ", " << inside[1]
            << ", " << inside[2] << " of " << runs << " runs\n";
  for (int p = 0; p < 3; ++p) EXPECT_GE(inside[p], 32) << p;
}

TEST(Identification, PlatformSpeedThroughTheLeadGivesTheSameFit) {
  const TrueDrive d;
  Telemetry rad = MultiSine(d, 1000.0, 5.0, 0.02, 0.1, 7);
  Telemetry lin = rad;
  const double lead = 0.005;
  for (double& v : lin.velocity) v *= lead / kTwoPi;
  IdentificationOptions options;
  const auto a = IdentifyDrive(rad, options);
  options.velocity_unit = VelocityUnit::kMetresPerS;
  options.lead_m = lead;
  const auto b = IdentifyDrive(lin, options);
  ASSERT_TRUE(a.ok() && b.ok()) << b.status();
  EXPECT_TRUE(NearRelative(b->inertia.value, a->inertia.value, 1e-9));
  EXPECT_TRUE(NearRelative(b->viscous.value, a->viscous.value, 1e-9));
  EXPECT_TRUE(NearRelative(b->coulomb.value, a->coulomb.value, 1e-7));
}

TEST(Identification, FitsTheReferenceMaxTrajectory) {
  // The physical max trajectory of the reference stage, repeated: motor
  // torque and platform speed as a drive would log them. Its acceleration
  // jumps at the quarter periods, where the smoothing window straddles the
  // jump; those few samples bias the fit a little. The Coulomb torque of the
  // reference stage is tiny (4.9e-5 N m): only bounded, not resolved.
  const StageModel stage = ReferenceStage();
  const auto env = TorqueEnvelope::Create(stage, {});
  ASSERT_TRUE(env.ok());
  PlannerOptions options;
  options.mode = PlannerMode::kPhysical;
  options.nodes = 2000;
  const double hz = 2.0;
  SampledTrajectory cycle;
  SampleMaxTrajectory(*env, stage.MetresPerRadian(), hz, options, cycle);
  Telemetry t;
  for (int rep = 0; rep < 5; ++rep) {
    for (Eigen::Index k = 0; k < options.nodes; ++k) {
      t.time_s.push_back(rep / hz + cycle.time_s[k]);
      t.torque_n_m.push_back(cycle.motor_torque_n_m[k]);
      t.velocity.push_back(cycle.velocity_m_s[k]);
    }
  }
  IdentificationOptions id;
  id.velocity_unit = VelocityUnit::kMetresPerS;
  id.lead_m = stage.screw.lead_m;
  id.half_window = 4;
  const auto fit = IdentifyDrive(t, id);
  ASSERT_TRUE(fit.ok()) << fit.status();
  std::cout << absl::StrFormat(
      "max trajectory fit: I %.5g (true %.5g), b %.5g (true %.5g), tau_c %.3g (true %.3g), "
      "residual %.4f N m, R^2 %.6f\n",
      fit->inertia.value, stage.EffectiveInertia(), fit->viscous.value,
      stage.viscous_damping_n_m_s_per_rad, fit->coulomb.value, stage.CoulombTorque(),
      fit->residual_rms_n_m, fit->r_squared);
  EXPECT_TRUE(NearRelative(fit->inertia.value, stage.EffectiveInertia(), 0.02));
  EXPECT_TRUE(NearRelative(fit->viscous.value, stage.viscous_damping_n_m_s_per_rad, 0.02));
  EXPECT_NEAR(fit->coulomb.value, stage.CoulombTorque(), 0.02);
}

TEST(Identification, RefusesRunsThatDoNotExciteTheModel) {
  Telemetry t;
  for (int i = 0; i < 500; ++i) {  // constant speed: no acceleration at all
    t.time_s.push_back(i * 1e-3);
    t.velocity.push_back(100.0);
    t.torque_n_m.push_back(1.0);
  }
  EXPECT_EQ(IdentifyDrive(t).status().code(), absl::StatusCode::kFailedPrecondition);
}

// Torque spikes on 1 % of the samples (glitches, or reversals faster than
// the window): the trimmed fit drops them and recovers the drive; the plain
// fit is pulled off.
TEST(Identification, TrimmedFitDropsOutliers) {
  const TrueDrive d;
  Telemetry t = MultiSine(d, 1000.0, 10.0, 0.0, 0.0, 3);
  std::mt19937_64 rng(11);
  std::uniform_int_distribution<size_t> pick(0, t.time_s.size() - 1);
  for (int k = 0; k < 100; ++k) t.torque_n_m[pick(rng)] += 2.0;  // [N m], always positive
  IdentificationOptions options;
  options.half_window = 5;
  const auto plain = IdentifyDrive(t, options);
  options.outlier_sigma = 3.0;
  const auto trimmed = IdentifyDrive(t, options);
  ASSERT_TRUE(plain.ok()) << plain.status();
  ASSERT_TRUE(trimmed.ok()) << trimmed.status();
  EXPECT_EQ(plain->samples_trimmed, 0);
  EXPECT_GE(trimmed->samples_trimmed, 80);
  EXPECT_LE(trimmed->samples_trimmed, 400);
  EXPECT_EQ(trimmed->samples_used + trimmed->samples_trimmed, plain->samples_used);
  EXPECT_TRUE(NearRelative(trimmed->inertia.value, d.inertia, 3e-3));
  EXPECT_NEAR(trimmed->coulomb.value, d.coulomb, 2e-3);
  EXPECT_GT(std::fabs(plain->coulomb.value - d.coulomb),
            5.0 * std::fabs(trimmed->coulomb.value - d.coulomb));
  EXPECT_LT(trimmed->residual_rms_n_m, 0.1 * plain->residual_rms_n_m);
  options.outlier_sigma = 0.5;
  EXPECT_EQ(IdentifyDrive(t, options).status().code(), absl::StatusCode::kInvalidArgument);
}

TEST(Identification, RejectsMalformedInput) {
  Telemetry t = MultiSine(TrueDrive{}, 1000.0, 1.0, 0.0, 0.0, 1);
  t.torque_n_m.pop_back();
  EXPECT_EQ(IdentifyDrive(t).status().code(), absl::StatusCode::kInvalidArgument);
  t = MultiSine(TrueDrive{}, 1000.0, 1.0, 0.0, 0.0, 1);
  t.time_s[10] = t.time_s[9];
  EXPECT_EQ(IdentifyDrive(t).status().code(), absl::StatusCode::kInvalidArgument);
  t = MultiSine(TrueDrive{}, 1000.0, 1.0, 0.0, 0.0, 1);
  IdentificationOptions options;
  options.velocity_unit = VelocityUnit::kMetresPerS;  // no lead given
  EXPECT_EQ(IdentifyDrive(t, options).status().code(), absl::StatusCode::kInvalidArgument);
  options = {};
  options.half_window = 1;
  EXPECT_EQ(IdentifyDrive(t, options).status().code(), absl::StatusCode::kInvalidArgument);
  // Fewer samples than one window plus the least rows of the regression.
  t.time_s.resize(12);
  t.torque_n_m.resize(12);
  t.velocity.resize(12);
  EXPECT_EQ(IdentifyDrive(t).status().code(), absl::StatusCode::kInvalidArgument);
}

TEST(Identification, StudentQuantileMatchesTables) {
  EXPECT_NEAR(StudentT975(1), 12.7062, 1e-4);
  EXPECT_NEAR(StudentT975(5), 2.5706, 1e-4);
  EXPECT_NEAR(StudentT975(10), 2.2281, 1e-4);
  EXPECT_NEAR(StudentT975(30), 2.0423, 1e-4);
  EXPECT_NEAR(StudentT975(1000000), 1.96, 1e-4);
}

}  // namespace
}  // namespace shuttle::planner

namespace shuttle::planner {
namespace {

// The cancel hook ends a fit at its next check, and is asked while smoothing.
TEST(Identification, CancelHookEndsTheFit) {
  const TrueDrive d;
  const Telemetry t = MultiSine(d, 1000.0, 100.0, 0.0, 0.0, 1);  // 100,000 samples
  IdentificationOptions options;
  int asked = 0;
  options.cancelled = [&asked] { return ++asked >= 2; };
  const absl::StatusOr<IdentificationResult> fit = IdentifyDrive(t, options);
  EXPECT_EQ(fit.status().code(), absl::StatusCode::kCancelled) << fit.status();
  EXPECT_EQ(asked, 2);
  options.cancelled = [] { return false; };
  EXPECT_TRUE(IdentifyDrive(t, options).ok());
}

}  // namespace
}  // namespace shuttle::planner
