// Benchmarks of the plan's reports: the planner calls behind the time-optimal,
// feasible-settings, periodic, thermal, energy and identification reports,
// and a whole Plan with its reports against the same Plan without them
// (PlanDetail), measured in the same process.
//
//   build/tests/bench/plan_reports_bench --benchmark_repetitions=5 \
//       --benchmark_report_aggregates_only=true
#include <algorithm>
#include <cmath>
#include <vector>

#include "benchmark/benchmark.h"
#include "shuttle/server/wire/conversion.h"
#include "shuttle/testing/plan_on_wire.h"
#include "shuttle/planner/closed_form.h"
#include "shuttle/planner/energy.h"
#include "shuttle/planner/feasible_settings.h"
#include "shuttle/planner/identification.h"
#include "shuttle/planner/max_trajectory.h"
#include "shuttle/planner/periodic_plan.h"
#include "shuttle/planner/reference_stage.h"
#include "shuttle/planner/root_finding.h"
#include "shuttle/planner/thermal.h"
#include "shuttle/planner/time_optimal.h"

namespace shuttle::planner {
namespace {

constexpr double kStrokeM = 0.04;  // [m] the reference example

const StageModel& Stage() {
  static const StageModel stage = ReferenceStage();
  return stage;
}

void TimeOptimalSolve(benchmark::State& state) {
  const auto env = TorqueEnvelope::Create(Stage(), {});
  const double stroke_rad = kStrokeM / Stage().MetresPerRadian();
  for (auto _ : state) benchmark::DoNotOptimize(SolveTimeOptimalMove(*env, stroke_rad));
}
BENCHMARK(TimeOptimalSolve)->Name("time_optimal_solve");

// A stroke that brakes before the speed limit (4 cm cruises at it, with no
// root to solve): the knot-bracketed Newton switch, against the bracketed
// Brent solve of the same closed forms it replaced (the baseline, here).
constexpr double kBrakingStrokeM = 0.015;  // [m]

void TimeOptimalSolveBraking(benchmark::State& state) {
  const auto env = TorqueEnvelope::Create(Stage(), {});
  const double stroke_rad = kBrakingStrokeM / Stage().MetresPerRadian();
  for (auto _ : state) benchmark::DoNotOptimize(SolveTimeOptimalMove(*env, stroke_rad));
}
BENCHMARK(TimeOptimalSolveBraking)->Name("time_optimal_solve/braking_1.5cm");

void TimeOptimalSwitchBrent(benchmark::State& state) {
  const auto env = TorqueEnvelope::Create(Stage(), {});
  const double stroke_rad = kBrakingStrokeM / Stage().MetresPerRadian();
  for (auto _ : state) {
    const AccelerationProfile up(env->drive_acceleration(), env->speed_cap_rad_s());
    const AccelerationProfile down(env->brake_acceleration(), env->speed_cap_rad_s());
    const auto excess = [&](double t) {
      const AccelerationProfile::State s = up.AtTime(t);
      return s.angle_rad + down.AtSpeed(s.speed_rad_s).angle_rad - stroke_rad;
    };
    const double t_hi = std::min(up.TimeToAngle(stroke_rad), up.top().time_s);
    benchmark::DoNotOptimize(SolveBracketed(excess, 0.0, t_hi, 1e-14));
  }
}
BENCHMARK(TimeOptimalSwitchBrent)->Name("time_optimal_solve/braking_1.5cm_brent_baseline");

// With the symmetric and paper-mode comparisons it reports.
void TimeOptimalPlan(benchmark::State& state) {
  TimeOptimalRequest request;
  request.stroke_m = kStrokeM;
  for (auto _ : state) benchmark::DoNotOptimize(PlanTimeOptimal(Stage(), request));
}
BENCHMARK(TimeOptimalPlan)->Name("time_optimal_plan");

void FeasibleSettingsPlan(benchmark::State& state) {
  FeasibleSettingsRequest request;
  request.stroke_m = kStrokeM;
  for (auto _ : state) benchmark::DoNotOptimize(PlanFeasibleSettings(Stage(), request));
}
BENCHMARK(FeasibleSettingsPlan)->Name("feasible_settings_plan");

void PeriodicPlan200(benchmark::State& state) {
  PeriodicPlanRequest request;
  for (auto _ : state) benchmark::DoNotOptimize(PlanPeriodic(Stage(), request));
}
BENCHMARK(PeriodicPlan200)->Name("periodic_plan_200_nodes");

void ThermalAndEnergy400(benchmark::State& state) {
  const auto env = TorqueEnvelope::Create(Stage(), {});
  PlannerOptions options;
  options.nodes = 400;
  SampledTrajectory cycle;
  SampleMaxTrajectory(*env, Stage().MetresPerRadian(), 2.7, options, cycle);
  for (auto _ : state) {
    benchmark::DoNotOptimize(CheckThermal(Stage().motor, cycle));
    benchmark::DoNotOptimize(ComputeCycleEnergy(cycle));
  }
}
BENCHMARK(ThermalAndEnergy400)->Name("thermal_and_energy_400_nodes");

// A run's worth of telemetry: 10 cycles at 1 kHz of a max trajectory.
void Identify4000(benchmark::State& state) {
  const auto env = TorqueEnvelope::Create(Stage(), {});
  PlannerOptions options;
  options.mode = PlannerMode::kPhysical;
  options.nodes = 4000;
  SampledTrajectory cycle;
  SampleMaxTrajectory(*env, Stage().MetresPerRadian(), 2.7, options, cycle);
  Telemetry telemetry;
  for (Eigen::Index k = 0; k < cycle.size(); ++k) {
    telemetry.time_s.push_back(cycle.time_s[k]);
    telemetry.torque_n_m.push_back(cycle.motor_torque_n_m[k]);
    telemetry.velocity.push_back(cycle.speed_rpm[k] * 2.0 * M_PI / 60.0);
  }
  for (auto _ : state) benchmark::DoNotOptimize(IdentifyDrive(telemetry));
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(telemetry.time_s.size()));
}
BENCHMARK(Identify4000)->Name("identify_4000_samples");

// One Plan RPC's computation, with and without the reports: the cost of
// a sweep point with and without paper_columns_only.
void PlanRpc(benchmark::State& state) {
  v1::PlanRequest request;
  request.mutable_max_rate()->set_stroke_m(kStrokeM);
  request.set_omit_trajectory(true);
  constexpr server::PlanDetail kDetails[] = {
      server::PlanDetail::kPaperOnly, server::PlanDetail::kFull, server::PlanDetail::kReports,
      server::PlanDetail::kAnswer};
  const server::PlanDetail detail = kDetails[state.range(0)];
  for (auto _ : state) benchmark::DoNotOptimize(testing::PlanOnWire(Stage(), request, detail));
}
// 0 paper only (fast sweep point), 1 full (Plan), 2 reports without the
// recommendation (sweep point), 3 result and recommendation (Execute).
BENCHMARK(PlanRpc)
    ->Name("plan_max_rate_rpc/paper_only_0_full_1_reports_2_answer_3")
    ->Arg(0)
    ->Arg(1)
    ->Arg(2)
    ->Arg(3);

// A fixed rate's Plan (the paper's full planner, then the settings that
// keep the rate) and a continuous duty's (the rate search with a thermal
// check per trial), both with every report.
void PlanFixedRateRpc(benchmark::State& state) {
  v1::PlanRequest request;
  request.mutable_fixed_rate()->set_stroke_m(kStrokeM);
  request.mutable_fixed_rate()->set_cycle_hz(2.0);
  request.set_omit_trajectory(true);
  for (auto _ : state) {
    benchmark::DoNotOptimize(testing::PlanOnWire(Stage(), request, server::PlanDetail::kFull));
  }
}
BENCHMARK(PlanFixedRateRpc)->Name("plan_fixed_rate_2hz_rpc");

void PlanDutyRpc(benchmark::State& state) {
  v1::PlanRequest request;
  request.mutable_max_rate()->set_stroke_m(kStrokeM);
  request.mutable_max_rate()->mutable_duty()->set_continuous(true);
  request.set_omit_trajectory(true);
  for (auto _ : state) {
    benchmark::DoNotOptimize(testing::PlanOnWire(Stage(), request, server::PlanDetail::kFull));
  }
}
BENCHMARK(PlanDutyRpc)->Name("plan_duty_continuous_rpc");

}  // namespace
}  // namespace shuttle::planner

BENCHMARK_MAIN();
