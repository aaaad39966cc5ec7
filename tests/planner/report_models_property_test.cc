// Seeded randomized properties of the physical-mode extensions (METHOD.md
// §5): the time-optimal stroke against an independent dynamic-programming
// search over admissible speed profiles and against the symmetric max rate;
// followable vendor settings; the periodic plan; energy and thermal
// invariants; identification. Cases and seed come from argv
// (property_main.cc); each failing case prints its stage as C++.
#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <random>
#include <vector>

#include "gtest/gtest.h"
#include "shuttle/planner/energy.h"
#include "shuttle/planner/feasible_settings.h"
#include "shuttle/planner/identification.h"
#include "shuttle/planner/periodic_plan.h"
#include "shuttle/planner/servo_planner.h"
#include "shuttle/planner/thermal.h"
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

constexpr double kInf = std::numeric_limits<double>::infinity();

// Runs `body` on Properties().cases random stages, with a reproducer trace.
template <typename Body>
void ForRandomStages(uint64_t salt, Body body) {
  std::mt19937_64 rng(Properties().seed ^ salt);
  for (int i = 0; i < Properties().cases; ++i) {
    const StageModel stage = RandomStage(rng);
    ASSERT_TRUE(stage.Validate().ok()) << stage.Validate() << "\n" << StageToCode(stage);
    SCOPED_TRACE(::testing::Message()
                 << "case " << i << " of seed " << Properties().seed << "; reproducer:\n"
                 << StageToCode(stage));
    body(stage, rng);
    if (::testing::Test::HasFatalFailure()) return;
  }
}

// A stroke that fits in a few hundred motor revolutions [m], within the travel.
double RandomStroke(const StageModel& stage, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(std::log(0.05), std::log(50.0));
  return std::exp(u(rng)) * stage.screw.lead_m;
}

// The least move time [s] over `theta` [rad] found by dynamic programming
// over speed profiles on a grid: angles theta_i, i = 0 .. n_steps, graded
// quadratically towards both ends (where the speed is low and the angle
// covered per unit of speed small), and speeds w_j = j w_top / levels. An
// edge runs at constant angular acceleration from (theta_i, w_j) to
// (theta_i', w_k):
//  - to the next angle (i' = i + 1) and any level the envelope allows, and
//  - over i' - i = 2 .. `max_span` angle steps to a neighbouring level
//    (k = j +- 1), so accelerations too small to change the level within one
//    step (creeping on the torque floor, nearing an asymptote) are
//    representable too.
// Its acceleration (w_k^2 - w_j^2) / (2 (theta_i' - theta_i)) must be
// within the drive envelope (speeding up) or the braking envelope (slowing
// down) at every speed it passes: the minimum over the edge's speed
// interval, from cell minima that probe both sides of every knot. So every
// path is a truly admissible motion, its time 2 (theta_i' - theta_i) /
// (w_j + w_k) per edge is exact, and the DP optimum is an upper bound of the
// true optimum that closes in on it as the grid is refined. It uses only the
// envelope's point evaluations (DriveTorque, BrakeTorque), not the closed
// forms under test. `top_used` is set when the best path touches the top
// level.
double DynamicProgrammingMoveTime(const TorqueEnvelope& env, double theta, int n_steps, int levels,
                                  int max_span, double w_top, bool* top_used) {
  const int half = n_steps / 2;
  std::vector<double> x(n_steps + 1);
  for (int i = 0; i <= n_steps; ++i) {
    const double f = i <= half ? double(i) / half : double(n_steps - i) / (n_steps - half);
    const double graded = 0.5 * theta * f * f;
    x[i] = i <= half ? graded : theta - graded;
  }
  x[n_steps] = theta;
  const double inertia = env.inertia_kg_m2();
  std::vector<double> w(levels + 1), u(levels + 1);
  for (int j = 0; j <= levels; ++j) {
    w[j] = w_top * j / levels;
    u[j] = w[j] * w[j];
  }
  // Knots where the envelope may turn or jump: probe both sides.
  std::vector<double> knots;
  for (const AffineSegment& seg : env.drive_acceleration()) knots.push_back(seg.speed_lo);
  const auto cell_min = [&](auto torque_at) {
    std::vector<double> out(levels);
    size_t knot = 0;
    for (int m = 0; m < levels; ++m) {
      double low = std::min(torque_at(w[m]), torque_at(w[m + 1]));
      while (knot < knots.size() && knots[knot] < w[m]) ++knot;
      for (size_t q = knot; q < knots.size() && knots[q] <= w[m + 1]; ++q) {
        low = std::min({low, torque_at(knots[q]), torque_at(std::nextafter(knots[q], kInf)),
                        torque_at(std::nextafter(knots[q], 0.0))});
      }
      out[m] = low / inertia;
    }
    return out;
  };
  const std::vector<double> drive = cell_min([&](double v) { return env.DriveTorque(v); });
  const std::vector<double> brake = cell_min([&](double v) { return env.BrakeTorque(v); });

  const int row = levels + 1;
  std::vector<double> cost(static_cast<size_t>(n_steps + 1) * row, kInf);
  std::vector<char> top(cost.size(), 0);
  cost[0] = 0.0;
  for (int i = 0; i < n_steps; ++i) {
    const auto relax = [&](int j, int to_step, int k) {
      const size_t from = static_cast<size_t>(i) * row + j;
      const size_t to = static_cast<size_t>(to_step) * row + k;
      const double c = cost[from] + 2.0 * (x[to_step] - x[i]) / (w[j] + w[k]);
      if (c < cost[to]) {
        cost[to] = c;
        top[to] = top[from] || k == levels;
      }
    };
    const double h = x[i + 1] - x[i];
    for (int j = 0; j <= levels; ++j) {
      if (!std::isfinite(cost[static_cast<size_t>(i) * row + j])) continue;
      if (j > 0) relax(j, i + 1, j);  // constant speed: always admissible
      double low = kInf;
      for (int k = j + 1; k <= levels; ++k) {  // speeding up within one step
        low = std::min(low, drive[k - 1]);
        if ((u[k] - u[j]) / (2.0 * h) > low) break;
        relax(j, i + 1, k);
      }
      low = kInf;
      for (int k = j - 1; k >= 0; --k) {  // slowing down within one step
        low = std::min(low, brake[k]);
        if ((u[j] - u[k]) / (2.0 * h) > low) break;
        if (k > 0 || i + 1 == n_steps) relax(j, i + 1, k);
      }
      for (int span = 2; span <= max_span && i + span <= n_steps; ++span) {
        const double length = x[i + span] - x[i];  // one level over `span` steps
        if (j < levels && (u[j + 1] - u[j]) / (2.0 * length) <= drive[j]) {
          relax(j, i + span, j + 1);
        }
        if (j > 0 && (u[j] - u[j - 1]) / (2.0 * length) <= brake[j - 1] &&
            (j > 1 || i + span == n_steps)) {
          relax(j, i + span, j - 1);
        }
      }
    }
  }
  const size_t end = static_cast<size_t>(n_steps) * row;
  *top_used = top[end] != 0;
  return cost[end];
}

TEST(ReportModelProperty, TimeOptimalBeatsEveryDiscretisedAdmissibleProfile) {
  // Two grids, the fine one's nodes and levels nested in the coarse one's:
  // 26 graded angle steps x 200 speed levels, and 52 x 800. The DP's best is
  // an upper bound (every path is admissible), so neither may beat the
  // closed form; the fine one must come within a few percent of it (so the
  // search is meaningful: about 1.5 % on average, 3-6 % at worst over 300
  // cases of several seeds), and refining must close in on average.
  constexpr int kCoarse[3] = {26, 200, 16};  // angle steps, speed levels, longest span
  constexpr int kFine[3] = {52, 800, 40};    // nested in the coarse grid's nodes and levels
  double worst_gap = 0.0, sum_gap = 0.0, sum_coarse_gap = 0.0;
  int checked = 0;
  ForRandomStages(101, [&](const StageModel& stage, std::mt19937_64& rng) {
    const auto env = TorqueEnvelope::Create(stage, {});
    ASSERT_TRUE(env.ok()) << env.status();
    const double theta = RandomStroke(stage, rng) / stage.MetresPerRadian();
    const TimeOptimalMove m = SolveTimeOptimalMove(*env, theta);
    ASSERT_TRUE(std::isfinite(m.move_time_s) && m.move_time_s > 0.0);
    // Speed grid: up to the cap, or to sqrt(2) times the optimum's peak speed
    // when that is lower (the best path must then stay below the top).
    const double cap2 = env->speed_cap_rad_s() * env->speed_cap_rad_s();
    const double u_top = std::min(cap2, 2.0 * m.switch_speed_rad_s * m.switch_speed_rad_s);
    const double w_top = std::sqrt(u_top);
    bool top_coarse = false, top_fine = false;
    const double coarse = DynamicProgrammingMoveTime(*env, theta, kCoarse[0], kCoarse[1],
                                                     kCoarse[2], w_top, &top_coarse);
    const double fine =
        DynamicProgrammingMoveTime(*env, theta, kFine[0], kFine[1], kFine[2], w_top, &top_fine);
    ASSERT_TRUE(std::isfinite(coarse) && std::isfinite(fine));
    EXPECT_GE(coarse, m.move_time_s * (1.0 - 1e-12)) << "the DP found a faster admissible motion";
    EXPECT_GE(fine, m.move_time_s * (1.0 - 1e-12)) << "the DP found a faster admissible motion";
    if (u_top < cap2) {
      EXPECT_FALSE(top_fine) << "the speed grid's top limited the search";
    }
    const double gap = fine / m.move_time_s - 1.0;
    const double coarse_gap = coarse / m.move_time_s - 1.0;
    EXPECT_LT(gap, 0.08) << "the DP search did not come near the optimum";
    worst_gap = std::max(worst_gap, gap);
    sum_gap += gap;
    sum_coarse_gap += coarse_gap;
    ++checked;
  });
  std::cout << "time-optimal vs DP over " << checked << " cases: mean excess "
            << 100 * sum_coarse_gap / std::max(checked, 1) << " % (coarse), "
            << 100 * sum_gap / std::max(checked, 1) << " % (fine), worst fine " << 100 * worst_gap
            << " %\n";
  // Refining closes in (on average: the edges of the two grids are not nested,
  // so a single case may not).
  EXPECT_LT(sum_gap, 0.8 * sum_coarse_gap);
}

TEST(ReportModelProperty, TimeOptimalIsNeverSlowerThanTheSymmetricMaxRate) {
  int skipped_stiff = 0;
  ForRandomStages(103, [&](const StageModel& stage, std::mt19937_64& rng) {
    TimeOptimalRequest request;
    request.stroke_m = RandomStroke(stage, rng);
    request.dwell_ms = rng() % 2 ? 0.0 : 2.0;
    request.envelope.level = rng() % 4 == 0 ? TorqueLevel::kRated : TorqueLevel::kPeak;
    request.envelope.friction = rng() % 5 != 0;
    SCOPED_TRACE(request.ToString());  // the request's reproducer, beside the stage's
    const auto plan = PlanTimeOptimal(stage, request);
    if (!plan.ok() &&
        plan.status().message().find("past the planner's bound") != absl::string_view::npos) {
      return;  // a stroke so short its rate is past the planner's bound
    }
    ASSERT_TRUE(plan.ok()) << plan.status();
    EXPECT_GE(plan->cycle_hz, plan->symmetric_cycle_hz * (1.0 - 1e-12));
    EXPECT_GE(plan->gain_over_symmetric, -1e-12);
    EXPECT_TRUE(NearRelative(plan->move_time_s,
                             plan->accelerate_time_s + plan->cruise_time_s + plan->brake_time_s,
                             1e-12));
    EXPECT_GT(plan->switch_position_m, 0.0);
    EXPECT_LE(plan->switch_position_m, request.stroke_m * (1 + 1e-9));
    EXPECT_LE(plan->peak_speed_rpm, stage.motor.max_speed_rpm * (1 + 1e-12));
    // The bang-bang move time by fixed RK4 steps (the vendor reference, no
    // acceleration limit); too stiff cases are counted, not checked.
    const auto env = TorqueEnvelope::Create(stage, request.envelope);
    ASSERT_TRUE(env.ok());
    double stiffest = 0.0;
    for (const auto* pieces : {&env->drive_acceleration(), &env->brake_acceleration()}) {
      for (const AffineSegment& p : *pieces) stiffest = std::max(stiffest, std::fabs(p.c1));
    }
    const double dt = std::min(plan->move_time_s / 10000, 0.02 / std::max(stiffest, 1e-300));
    if (plan->move_time_s / dt > 2e6) {
      ++skipped_stiff;
      return;
    }
    // No acceleration limit; the velocity limit just above the optimum's peak
    // (or the cap), so the reference's braking table stops there.
    const VendorSettings unlimited{
        1, std::min(stage.motor.max_speed_rpm, 1.05 * plan->peak_speed_rpm), 1e12, 0.0, 0.0};
    const double ref =
        ReferenceVendorMoveTime(*env, request.stroke_m / stage.MetresPerRadian(), unlimited, dt);
    EXPECT_TRUE(NearRelative(plan->move_time_s, ref, 1e-5));
  });
  std::cout << "time-optimal reference: " << skipped_stiff << " stiff cases not stepped\n";
  EXPECT_LE(skipped_stiff, Properties().cases / 10);
}

TEST(ReportModelProperty, SampledTimeOptimalCycleStaysOnTheEnvelope) {
  ForRandomStages(104, [](const StageModel& stage, std::mt19937_64& rng) {
    const auto env = TorqueEnvelope::Create(stage, {});
    ASSERT_TRUE(env.ok());
    const double r = stage.MetresPerRadian();
    const double stroke = RandomStroke(stage, rng);
    SampledTrajectory c;
    SampleTimeOptimalCycle(*env, r, stroke / r, 0.001, 4000, c);
    for (Eigen::Index k = 0; k < c.size(); ++k) {
      const double w = c.velocity_m_s[k] / r;
      ASSERT_TRUE(std::isfinite(c.position_m[k]) && std::isfinite(c.motor_torque_n_m[k])) << k;
      EXPECT_LE(std::fabs(c.motor_torque_n_m[k]), env->MotorTorque(w) * (1 + 1e-9) + 1e-12) << k;
      EXPECT_LE(std::fabs(w), env->speed_cap_rad_s() * (1 + 1e-12)) << k;
      EXPECT_GE(c.position_m[k], -1e-9 * stroke) << k;
      EXPECT_LE(c.position_m[k], stroke * (1 + 1e-9)) << k;
    }
    EXPECT_NEAR(c.position_m[2000], stroke, 1e-9 * stroke);
    // Energy over the closed cycle: the net shaft work is what friction took,
    // to the sampling's accuracy. The torque jumps at the switches; the
    // trapezoid rule errs by at most half a jump times the step there, so
    // half the sum of |power change| x step bounds the sampling error.
    const auto e = ComputeCycleEnergy(c);
    ASSERT_TRUE(e.ok()) << e.status();
    double sampling = 0.0;
    for (Eigen::Index k = 0; k + 1 < c.size(); ++k) {
      const double p0 = c.motor_torque_n_m[k] * c.velocity_m_s[k] / r;
      const double p1 = c.motor_torque_n_m[k + 1] * c.velocity_m_s[k + 1] / r;
      sampling += 0.5 * std::fabs(p1 - p0) * (c.time_s[k + 1] - c.time_s[k]);
    }
    EXPECT_NEAR(e->net_mechanical_work_j, e->friction_work_j, sampling + 1e-9 * e->motoring_work_j);
    EXPECT_LE(e->regenerated_share, 1.0 + 1e-12);
    EXPECT_GE(e->friction_work_j, 0.0);
    const auto t = CheckThermal(stage.motor, c);
    ASSERT_TRUE(t.ok()) << t.status();
    EXPECT_EQ(t->continuous, t->rms_torque_n_m <= t->rated_torque_n_m);
    EXPECT_EQ(t->continuous, std::isinf(t->time_allowed_s));
    EXPECT_GE(t->time_allowed_s, 0.0);
  });
}

TEST(ReportModelProperty, FeasibleSettingsAreFollowedAndNoVelocityLimitDoesBetter) {
  ForRandomStages(105, [](const StageModel& stage, std::mt19937_64& rng) {
    FeasibleSettingsRequest request;
    request.round_for_drive = false;  // the exact optimum, before the drive's rounding
    request.stroke_m = RandomStroke(stage, rng);
    request.options.dwell_ms = 0.0;
    const auto fs = PlanFeasibleSettings(stage, request);
    ASSERT_TRUE(fs.ok()) << fs.status();
    const auto env = TorqueEnvelope::Create(stage, {});
    ASSERT_TRUE(env.ok());
    const Followability f = CheckFollowable(*env, fs->settings);
    EXPECT_TRUE(f.followable) << f.binding.detail;
    // The prediction integrates min(a_cmd, envelope): it is the command.
    EXPECT_TRUE(NearRelative(fs->prediction.move_time_s, fs->move_time_s, 1e-9));
    EXPECT_GE(fs->shortfall, -1e-9);
    // A grid of velocity limits, each with its largest followable acceleration.
    const double theta =
        CountsToStroke(stage, fs->settings.distance_counts) / stage.MetresPerRadian();
    for (int i = 1; i <= 2000; ++i) {
      const double v = env->speed_cap_rad_s() * i / 2000.0;
      const double a = FollowableAcceleration(*env, v);
      if (!(a > 0.0)) continue;  // no acceleration left at this speed: never reached
      const double t = theta * a >= v * v ? theta / v + v / a : 2.0 * std::sqrt(theta / a);
      ASSERT_GE(t, fs->move_time_s * (1.0 - 1e-7)) << "v = " << v;
    }
    // Followability agrees with the envelope at sampled speeds.
    std::uniform_real_distribution<double> u(0.0, 1.0);
    VendorSettings vs = fs->settings;
    vs.vel_limit_rpm = stage.motor.max_speed_rpm * (0.2 + 0.8 * u(rng));
    vs.acc_limit_rpm_s =
        RadPerS2ToRpmPerS(env->DriveTorque(0.0) / env->inertia_kg_m2()) * (0.05 + u(rng));
    const Followability g = CheckFollowable(*env, vs);
    const double a_cmd = RpmPerSToRadPerS2(vs.acc_limit_rpm_s);
    const double v_lim = RpmToRadPerS(vs.vel_limit_rpm);
    bool fails = false;
    for (int i = 0; i < 1000; ++i) {
      const double w = v_lim * i / 1000.0;
      fails |= env->DriveTorque(w) / env->inertia_kg_m2() < a_cmd * (1 - 1e-9);
    }
    if (fails) {
      EXPECT_FALSE(g.followable);
    }
    if (!g.followable) {
      const double w0 = RpmToRadPerS(g.first_failing_speed_rpm);
      const double w1 = RpmToRadPerS(g.failing_until_rpm);
      EXPECT_LE(w0, w1);
      const double mid = 0.5 * (w0 + w1);
      if (w1 > w0) {
        EXPECT_LT(env->DriveTorque(mid) / env->inertia_kg_m2(), a_cmd * (1 + 1e-9));
      }
    }
  });
}

TEST(ReportModelProperty, PeriodicPlanIsExactlyPeriodicFeasibleAndMaximal) {
  ForRandomStages(106, [](const StageModel& stage, std::mt19937_64& rng) {
    std::uniform_int_distribution<int> shape(0, 4);
    PeriodicPlanRequest request;
    request.profile.shape = static_cast<ProfileShape>(shape(rng));
    request.nodes = 200;
    ServoOptions servo;
    servo.planner.mode = PlannerMode::kPhysical;
    const auto rate = PlanMaxRate(stage, {RandomStroke(stage, rng), servo});
    ASSERT_TRUE(rate.ok()) << rate.status();
    std::uniform_real_distribution<double> factor(0.2, 3.0);
    request.cycle_hz = std::min(rate->cycle_hz * factor(rng), kMaxCycleHz);
    SCOPED_TRACE(request.ToString());
    const auto plan = PlanPeriodic(stage, request);
    if (!plan.ok() &&
        plan.status().message().find("below the planner's bound") != absl::string_view::npos) {
      return;
    }
    ASSERT_TRUE(plan.ok()) << plan.status();
    const auto env = TorqueEnvelope::Create(stage, {});
    ASSERT_TRUE(env.ok());
    const SampledTrajectory& t = plan->trajectory;
    const Eigen::Index last = t.size() - 1;
    EXPECT_NEAR(t.position_m[last], t.position_m[0], 1e-12 * plan->stroke_m);
    EXPECT_NEAR(t.velocity_m_s[last], 0.0, 1e-9 * plan->stroke_m * request.cycle_hz);
    const double r = stage.MetresPerRadian();
    const auto worst = [&](double d) {
      SampledTrajectory s;
      SampleProfile(request.profile, d, request.cycle_hz, request.nodes, s);
      double u = 0.0;
      for (Eigen::Index k = 0; k < s.size(); ++k) {
        const double w = s.velocity_m_s[k] / r;
        const double motor =
            env->inertia_kg_m2() * s.acceleration_m_s2[k] / r + env->FrictionTorque(w);
        u = std::max(u, std::fabs(motor) / env->MotorTorque(w));
      }
      return u;
    };
    EXPECT_LE(worst(plan->stroke_m), 1.0 + 1e-9);
    const Limit limit = plan->binding.limit;
    if (limit == Limit::kTorqueEnvelope || limit == Limit::kTorqueFloor) {
      EXPECT_GT(worst(plan->stroke_m * (1 + 1e-6)), 1.0) << "a longer stroke is feasible";
    } else {
      EXPECT_TRUE(limit == Limit::kSpeedCap || limit == Limit::kTravel) << LimitName(limit);
    }
  });
}

TEST(ReportModelProperty, IdentificationRecoversRandomDrives) {
  ForRandomStages(107, [](const StageModel& stage, std::mt19937_64& rng) {
    // The stage's own inertia and friction, a multi-sine near a tenth of its
    // speed cap, noise-free: recovered to the smoothing bias.
    const double inertia = stage.EffectiveInertia();
    const double b = stage.viscous_damping_n_m_s_per_rad;
    const double tc = stage.CoulombTorque();
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const double w_amp = 0.1 * RpmToRadPerS(stage.motor.max_speed_rpm);
    const double f0 = 0.5 + u(rng);  // [Hz]; tones up to 3.6 Hz: smoothing bias < 1e-3
    Telemetry t;
    for (int i = 0; i < 4000; ++i) {
      const double time = i * 1e-3;
      const double p1 = kTwoPi * f0 * time, p2 = kTwoPi * 2.37 * f0 * time + 0.4;
      const double w = w_amp * (std::sin(p1) + 0.6 * std::sin(p2));
      const double alpha = w_amp * kTwoPi * f0 * (std::cos(p1) + 0.6 * 2.37 * std::cos(p2));
      t.time_s.push_back(time);
      t.velocity.push_back(w);
      t.torque_n_m.push_back(inertia * alpha + b * w + tc * (w > 0 ? 1 : -1));
    }
    IdentificationOptions options;
    options.half_window = 4;
    const auto fit = IdentifyDrive(t, options);
    ASSERT_TRUE(fit.ok()) << fit.status();
    const double scale = inertia * w_amp * kTwoPi * f0 + b * w_amp + tc;  // torque scale
    EXPECT_NEAR(fit->inertia.value, inertia, 2e-3 * inertia);
    EXPECT_NEAR(fit->viscous.value * w_amp, b * w_amp, 1e-4 * scale);
    EXPECT_NEAR(fit->coulomb.value, tc, 1e-4 * scale);
  });
}

}  // namespace
}  // namespace shuttle::planner
