// Seeded randomized properties over valid stages and curves. Each case's
// stage is printed as C++ on failure (a reproducer); --cases and --seed come
// from argv (property_main.cc).
#include <cmath>
#include <iostream>
#include <limits>
#include <random>

#include "gtest/gtest.h"
#include "shuttle/planner/closed_form.h"
#include "shuttle/planner/full_planner.h"
#include "shuttle/planner/max_trajectory.h"
#include "shuttle/planner/root_finding.h"
#include "shuttle/planner/servo_planner.h"
#include "shuttle/planner/time_optimal.h"
#include "shuttle/planner/units.h"
#include "shuttle/planner/vendor.h"
#include "shuttle/testing/reference_integrator.h"
#include "test_support.h"

namespace shuttle::planner {
namespace {

using testing::NearRelative;
using testing::Properties;
using testing::RandomStage;
using testing::StageToCode;

// Runs `body` on Properties().cases random stages, with a reproducer trace.
template <typename Body>
void ForRandomStages(uint64_t salt, Body body) {
  std::mt19937_64 rng(Properties().seed ^ salt);
  for (int i = 0; i < Properties().cases; ++i) {
    const StageModel stage = RandomStage(rng);
    ASSERT_TRUE(stage.Validate().ok()) << stage.Validate() << "\n" << StageToCode(stage);
    SCOPED_TRACE(::testing::Message() << "case " << i << " of seed " << Properties().seed
                                      << "; reproducer:\n"
                                      << StageToCode(stage));
    body(stage, rng);
    if (::testing::Test::HasFatalFailure()) return;
  }
}

// True where the peak curve ends in a cliff: torque left at its last point,
// below the speed cap (the torque then drops to the floor).
bool HasCliff(const StageModel& stage) {
  const CurvePoint& last = stage.motor.peak.points.back();
  return last.torque_n_m > 0.0 && last.speed_rpm < stage.motor.max_speed_rpm;
}

// A stroke that fits in a few hundred motor revolutions [m].
double RandomStroke(const StageModel& stage, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(std::log(0.05), std::log(50.0));
  return std::exp(u(rng)) * stage.screw.lead_m;
}

TEST(Property, TorqueNeverLeavesTheEnvelope) {
  ForRandomStages(1, [](const StageModel& stage, std::mt19937_64& rng) {
    std::uniform_int_distribution<int> shape(0, 4);
    FixedRateRequest request;
    request.profile.shape = static_cast<ProfileShape>(shape(rng));
    request.stroke_m = RandomStroke(stage, rng);
    request.options.mode = rng() % 2 ? PlannerMode::kPaper : PlannerMode::kPhysical;
    ServoOptions servo;
    servo.planner = request.options;
    const auto rate = PlanMaxRate(stage, {request.stroke_m, servo});
    ASSERT_TRUE(rate.ok()) << rate.status();
    std::uniform_real_distribution<double> factor(0.3, 3.0);
    request.cycle_hz = std::min(rate->cycle_hz * factor(rng), kMaxCycleHz);
    const auto plan = PlanFixedRate(stage, request);
    ASSERT_TRUE(plan.ok()) << plan.status();
    const auto env = TorqueEnvelope::Create(stage, request.options.envelope);
    ASSERT_TRUE(env.ok());
    const double r = stage.MetresPerRadian();
    for (Eigen::Index k = 0; k < plan->real.size(); ++k) {
      ASSERT_TRUE(std::isfinite(plan->real.position_m[k]) &&
                  std::isfinite(plan->real.motor_torque_n_m[k]))
          << "node " << k;
      // The real-torque branch bounds at the desired speed; the max trajectory at its own.
      const double w = (plan->branch == Branch::kRealTorque ? plan->desired.velocity_m_s[k]
                                                            : plan->real.velocity_m_s[k]) /
                       r;
      const double net = plan->real.net_torque_n_m[k];
      const double tol = 1e-9 * (1.0 + env->MotorTorque(w));
      if (request.options.mode == PlannerMode::kPaper) {
        ASSERT_LE(std::fabs(net), env->DriveTorque(w) + tol) << "node " << k;
      } else {
        ASSERT_LE(std::fabs(net + env->FrictionTorque(w)), env->MotorTorque(w) + tol)
            << "node " << k;
      }
      // The real-torque branch integrates capped torque open loop and may
      // overshoot the speed cap; it must then say so.
      if (std::fabs(plan->real.speed_rpm[k]) > stage.motor.max_speed_rpm * (1 + 1e-9)) {
        ASSERT_EQ(plan->branch, Branch::kRealTorque) << "node " << k;
        bool warned = false;
        for (const std::string& w : plan->warnings) warned |= w.find("speed limit") != w.npos;
        ASSERT_TRUE(warned) << "node " << k << " at " << plan->real.speed_rpm[k] << " rpm";
      }
    }
  });
}

TEST(Property, MaxRateFallsAsStrokeGrowsAndAsLoadGrows) {
  ForRandomStages(2, [](const StageModel& stage, std::mt19937_64& rng) {
    ServoOptions options;
    options.planner.mode = rng() % 2 ? PlannerMode::kPaper : PlannerMode::kPhysical;
    const double stroke = RandomStroke(stage, rng);
    const auto a = PlanMaxRate(stage, {stroke, options});
    const auto b = PlanMaxRate(stage, {stroke * 1.1, options});
    StageModel heavier = stage;
    heavier.load_mass_kg += 5.0 + stage.load_mass_kg;
    const auto c = PlanMaxRate(heavier, {stroke, options});
    ASSERT_TRUE(a.ok() && b.ok() && c.ok()) << a.status() << b.status() << c.status();
    if (options.planner.mode == PlannerMode::kPhysical) {
      EXPECT_LT(b->cycle_hz, a->cycle_hz);
      EXPECT_LT(c->cycle_hz, a->cycle_hz);
    } else {
      EXPECT_LT(b->cycle_hz, a->cycle_hz);
      // The paper's explicit steps can reach the speed cap in the first
      // step, whatever the inertia: then load does not change the rate, so
      // the check is non-strict. Where the curve ends in a cliff (torque left
      // at its last point, below the cap) a step overshoots the cliff by an
      // amount that depends on the inertia, and the scheme is not monotone
      // in load at all: no check there (physical mode is checked above).
      if (!HasCliff(stage)) {
        EXPECT_LE(c->cycle_hz, a->cycle_hz * (1 + 1e-10));
      }
    }
    // Strokes shrink as rates grow (not in paper mode over a cliff, as above).
    const auto s1 = PlanStrokeForRate(stage, {a->cycle_hz * 1.2, options});
    ASSERT_TRUE(s1.ok());
    if (options.planner.mode == PlannerMode::kPhysical || !HasCliff(stage)) {
      EXPECT_LT(s1->stroke_m, stroke);
    }
  });
}

TEST(Property, ClosedFormAgreesWithTheReferenceIntegrator) {
  // Tolerance 1e-9 relative: the reference locates every knot (where the
  // acceleration may jump) and steps RK4 20k times, ~1e-12 accurate here.
  ForRandomStages(3, [](const StageModel& stage, std::mt19937_64& rng) {
    const auto env = TorqueEnvelope::Create(stage, {});
    ASSERT_TRUE(env.ok()) << env.status();
    const AccelerationProfile profile(env->drive_acceleration(), env->speed_cap_rad_s());
    std::uniform_real_distribution<double> u(0.05, 3.0);
    const double t = u(rng) * env->speed_cap_rad_s() * env->inertia_kg_m2() /
                     env->DriveTorque(0.0);  // around the time to reach the cap
    const AccelerationProfile::State exact = profile.AtTime(t);
    const ReferenceState ref = ReferenceFromRest(*env, t, 20000);
    EXPECT_TRUE(NearRelative(exact.angle_rad, ref.angle_rad, 1e-9)) << "t = " << t;
    EXPECT_TRUE(NearRelative(exact.speed_rad_s, ref.speed_rad_s, 1e-9)) << "t = " << t;
  });
}

TEST(Property, VendorPredictionAgreesWithFixedStepping) {
  // Cases whose stiffest piece would need over 2e6 fixed steps are not
  // checked; they are counted, and must stay a small minority.
  int skipped_stiff = 0;
  ForRandomStages(4, [&skipped_stiff](const StageModel& stage, std::mt19937_64& rng) {
    const auto env = TorqueEnvelope::Create(stage, {});
    ASSERT_TRUE(env.ok());
    std::uniform_real_distribution<double> u(0.1, 2.0);
    VendorSettings vs;
    vs.distance_counts = std::max<int64_t>(1, StrokeToCounts(stage, RandomStroke(stage, rng)));
    vs.vel_limit_rpm = stage.motor.max_speed_rpm * std::min(1.0, u(rng));
    vs.acc_limit_rpm_s = u(rng) * RadPerS2ToRpmPerS(env->DriveTorque(0) / env->inertia_kg_m2());
    const auto p = PredictVendorCycle(stage, EnvelopeOptions{}, vs);
    ASSERT_TRUE(p.ok()) << p.status();
    ASSERT_TRUE(std::isfinite(p->predicted_cycle_hz) && p->predicted_cycle_hz > 0);
    EXPECT_GE(p->move_time_s, p->commanded_move_time_s * (1 - 1e-12));
    const double stroke_rad = CountsToStroke(stage, vs.distance_counts) / stage.MetresPerRadian();
    // A fixed step must resolve the stiffest piece (time constant 1/|c1|).
    double stiffest = 0.0;
    for (const auto* pieces : {&env->drive_acceleration(), &env->brake_acceleration()}) {
      for (const AffineSegment& piece : *pieces) stiffest = std::max(stiffest, std::fabs(piece.c1));
    }
    const double dt = std::min(p->move_time_s / 20000, 0.02 / std::max(stiffest, 1e-300));
    if (p->move_time_s / dt > 2e6) {  // too stiff for a fixed step in a unit test
      ++skipped_stiff;
      return;
    }
    const double ref = ReferenceVendorMoveTime(*env, stroke_rad, vs, dt);
    // The reference interpolates its braking table and the switch linearly
    // within a step of T/20000: errors up to ~1.5e-6 seen over 2000 cases.
    EXPECT_TRUE(NearRelative(p->move_time_s, ref, 1e-5)) << "counts " << vs.distance_counts;
  });
  std::cout << "vendor reference: " << skipped_stiff << " of " << Properties().cases
            << " cases too stiff for fixed steps, not checked\n";
  EXPECT_LE(skipped_stiff, Properties().cases / 10);
}

TEST(Property, CountsRoundTrip) {
  ForRandomStages(5, [](const StageModel& stage, std::mt19937_64& rng) {
    std::uniform_int_distribution<int64_t> counts(1, 10'000'000);
    const int64_t n = counts(rng);
    EXPECT_EQ(StrokeToCounts(stage, CountsToStroke(stage, n)), n);
    const double stroke = RandomStroke(stage, rng);
    const double per_count = stage.screw.lead_m / stage.motor.encoder_counts_per_rev;
    EXPECT_LE(std::fabs(CountsToStroke(stage, StrokeToCounts(stage, stroke)) - stroke),
              0.5 * per_count * (1 + 1e-9));
  });
}

// The fused paper step (RawDriveAt with a cursor) is the scheme as the
// envelope states it: DriveTorque and FloorActive at every step, bit for bit.
TEST(Property, PaperQuarterIsTheEnvelopesSchemeBitForBit) {
  ForRandomStages(31, [](const StageModel& stage, std::mt19937_64& rng) {
    for (const bool friction : {true, false}) {
      const absl::StatusOr<TorqueEnvelope> env =
          TorqueEnvelope::Create(stage, {TorqueLevel::kPeak, friction});
      ASSERT_TRUE(env.ok()) << env.status();
      std::uniform_real_distribution<double> log_quarter(std::log(1e-4), std::log(5.0));
      const double quarter_s = std::exp(log_quarter(rng));
      const int steps = 1 + static_cast<int>(rng() % 300);
      // The scheme written with the envelope's own accessors.
      const double dt = quarter_s / steps;
      const double cap = env->speed_cap_rad_s();
      double w = 0.0, angle = 0.0;
      bool floor = false;
      for (int j = 0; j < steps; ++j) {
        floor |= (w < cap && env->FloorActive(w));
        const double a = w >= cap ? 0.0 : env->DriveTorque(w) / env->inertia_kg_m2();
        const double w_next = std::min(w + a * dt, cap);
        angle += w * dt + 0.5 * (w_next - w) * dt;
        w = w_next;
      }
      const QuarterResult q = PaperQuarter(*env, quarter_s, steps);
      EXPECT_EQ(q.angle_rad, angle) << quarter_s << " s, " << steps << " steps";
      EXPECT_EQ(q.peak_speed_rad_s, w);
      EXPECT_EQ(q.leans_on_floor, floor);
      const PaperQuarterSlope with_slope = PaperQuarterWithSlope(*env, quarter_s, steps);
      EXPECT_EQ(with_slope.quarter.angle_rad, angle);
      // The carried slope against a central difference of the scheme
      // (where no step crosses the cap or a knot between the two).
      const double h = 1e-7 * quarter_s;
      const double fd = (PaperQuarter(*env, quarter_s + h, steps).angle_rad -
                         PaperQuarter(*env, quarter_s - h, steps).angle_rad) /
                        (2.0 * h);
      EXPECT_NEAR(with_slope.angle_per_quarter_period, fd,
                  1e-5 * std::fabs(fd) + 1e-9 * angle / quarter_s);
    }
  });
}

// The paper-mode max rate (a safeguarded Newton solve) is the root the
// former bracketed solve found, to 1e-12, at any stage, stroke and node count.
TEST(Property, PaperRateIsTheBracketedSolvesRoot) {
  ForRandomStages(37, [](const StageModel& stage, std::mt19937_64& rng) {
    ServoOptions options;
    options.planner.envelope.friction = rng() % 4 != 0;
    const int node_choices[] = {8, 40, 200, 1000};
    options.planner.nodes = node_choices[rng() % 4];
    const double stroke_m = RandomStroke(stage, rng);
    const MaxRateRequest request{stroke_m, options};
    SCOPED_TRACE(request.ToString());  // the failing request, as C++ to paste
    const absl::StatusOr<ServoPlan> plan = PlanMaxRate(stage, request);
    const absl::StatusOr<TorqueEnvelope> env =
        TorqueEnvelope::Create(stage, options.planner.envelope);
    ASSERT_TRUE(env.ok()) << env.status();
    // The former solve: Brent on [exact / 1.25, exact * 1.25], widened.
    const AccelerationProfile profile(env->drive_acceleration(), env->speed_cap_rad_s());
    const double half_angle = 0.5 * stroke_m / stage.MetresPerRadian();
    const double exact_hz = 0.25 / profile.TimeToAngle(half_angle);
    const auto excess = [&](double f) {
      return PaperQuarter(*env, 0.25 / f, options.planner.nodes / 4).angle_rad - half_angle;
    };
    double lo = exact_hz / 1.25, hi = exact_hz * 1.25;
    for (int i = 0; i < 60 && excess(lo) < 0.0; ++i) lo /= 2.0;
    for (int i = 0; i < 60 && excess(hi) > 0.0; ++i) hi *= 2.0;
    const absl::StatusOr<double> former = SolveBracketed(excess, lo, hi, 1e-13);
    ASSERT_TRUE(former.ok()) << former.status();
    if (!(*former <= kMaxCycleHz)) {
      EXPECT_FALSE(plan.ok());  // past the planner's bound both ways
      return;
    }
    ASSERT_TRUE(plan.ok()) << plan.status();
    // A root of the same stepped scheme, to rounding.
    const double ulps = 64.0 * std::numeric_limits<double>::epsilon() * half_angle;
    EXPECT_LE(std::fabs(excess(plan->cycle_hz)), ulps) << plan->cycle_hz;
    if (NearRelative(plan->cycle_hz, *former, 1e-12)) return;
    // Or another root: with coarse steps the stepped quarter's angle is not
    // monotone in its period (a longer step jumps past the curve's knee),
    // and the two solves can settle on different roots. Then the scheme
    // really has a root between them that is not a crossing of one sign.
    EXPECT_LE(std::fabs(excess(*former)), ulps);
    bool not_monotone = false;
    const double a = std::min(plan->cycle_hz, *former), b = std::max(plan->cycle_hz, *former);
    double previous = excess(a);
    for (int k = 1; k <= 64 && !not_monotone; ++k) {
      const double g = excess(a + (b - a) * k / 64.0);
      not_monotone = g > previous + ulps;  // g must fall with f where it is monotone
      previous = g;
    }
    EXPECT_TRUE(not_monotone || std::fabs(excess(0.5 * (a + b))) <= ulps)
        << plan->cycle_hz << " vs " << *former << ": a monotone stretch with two roots";
  });
}

// The time-optimal switch (the knots bracket it in one pair of pieces, then
// Newton) is the root a bracketed solve of the same closed forms finds.
TEST(Property, TimeOptimalSwitchIsTheBracketedRoot) {
  ForRandomStages(41, [](const StageModel& stage, std::mt19937_64& rng) {
    for (const bool friction : {true, false}) {
      const absl::StatusOr<TorqueEnvelope> env =
          TorqueEnvelope::Create(stage, {TorqueLevel::kPeak, friction});
      ASSERT_TRUE(env.ok()) << env.status();
      const AccelerationProfile up(env->drive_acceleration(), env->speed_cap_rad_s());
      const AccelerationProfile down(env->brake_acceleration(), env->speed_cap_rad_s());
      // Short strokes too: most moves of a random stage brake before the top.
      std::uniform_real_distribution<double> log_fraction(std::log(1e-4), std::log(2.0));
      const double full_rad =
          up.reaches_top() ? up.top().angle_rad + down.AtSpeed(up.top_speed()).angle_rad : 100.0;
      const double stroke_rad = std::exp(log_fraction(rng)) * full_rad;
      const auto excess = [&](double t) {
        const AccelerationProfile::State s = up.AtTime(t);
        return s.angle_rad + down.AtSpeed(s.speed_rad_s).angle_rad - stroke_rad;
      };
      const TimeOptimalMove m = SolveTimeOptimalMove(*env, stroke_rad);
      if (up.reaches_top() && excess(up.top().time_s) <= 0.0) {
        EXPECT_TRUE(m.cruises);
        continue;
      }
      const double t_hi =
          std::min(up.TimeToAngle(stroke_rad),
                   up.reaches_top() ? up.top().time_s : std::numeric_limits<double>::infinity());
      const absl::StatusOr<double> former = SolveBracketed(excess, 0.0, t_hi, 1e-14);
      ASSERT_TRUE(former.ok()) << former.status();
      EXPECT_FALSE(m.cruises);
      EXPECT_TRUE(NearRelative(m.accelerate_time_s, *former, 1e-12))
          << "stroke " << stroke_rad << " rad: " << m.accelerate_time_s << " vs " << *former;
      EXPECT_LE(std::fabs(excess(m.accelerate_time_s)), 1e-10 * stroke_rad);
    }
  });
}

}  // namespace
}  // namespace shuttle::planner
