// Planner benchmarks: each closed-form path beside the fixed-step reference
// that checks it, at equal or better accuracy, in the same binary. The
// reference's step is chosen so that its error (reported as a counter,
// relative to the closed form) is at most 1e-9.
//
//   build/tests/bench/planner_bench --benchmark_repetitions=5 \
//       --benchmark_report_aggregates_only=true
#include <cmath>
#include <vector>

#include "benchmark/benchmark.h"
#include "ratio_reporter.h"
#include "shuttle/planner/closed_form.h"
#include "shuttle/planner/full_planner.h"
#include "shuttle/planner/reference_stage.h"
#include "shuttle/planner/servo_planner.h"
#include "shuttle/planner/units.h"
#include "shuttle/planner/vendor.h"
#include "shuttle/testing/reference_integrator.h"

namespace shuttle::planner {
namespace {

constexpr double kStrokeM = 0.04;           // [m] the reference example
constexpr double kReferenceDtS = 2e-6;      // [s] RK4 step: max-rate error ~1e-11
constexpr double kVendorReferenceDtS = 2e-6;

const StageModel& Stage() {
  static const StageModel stage = ReferenceStage();
  return stage;
}

ServoOptions Physical() {
  ServoOptions o;
  o.planner.mode = PlannerMode::kPhysical;
  return o;
}

// Max cycle rate for one stroke: the whole public call (validation,
// envelope, closed-form inversion, vendor settings and prediction).
void MaxRateClosedForm(benchmark::State& state) {
  const ServoOptions options = Physical();
  for (auto _ : state) {
    auto plan = PlanMaxRate(Stage(), {kStrokeM, options});
    benchmark::DoNotOptimize(plan);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(MaxRateClosedForm)->Name("max_rate/closed_form");

// The same Plan on an envelope built once (as a Plan's reports and a sweep's
// grid cell share it): vendor settings and their prediction included.
void MaxRateOnBuiltEnvelope(benchmark::State& state) {
  const ServoOptions options = Physical();
  const auto env = TorqueEnvelope::Create(Stage(), options.planner.envelope);
  for (auto _ : state) {
    auto plan = PlanMaxRate(Stage(), *env, {kStrokeM, options});
    benchmark::DoNotOptimize(plan);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(MaxRateOnBuiltEnvelope)->Name("max_rate_on_built_envelope");

void EnvelopeCreate(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(TorqueEnvelope::Create(Stage(), {}));
}
BENCHMARK(EnvelopeCreate)->Name("torque_envelope_create");

void MaxRateReference(benchmark::State& state);

// The solve alone on a prebuilt envelope: the closed-form inversion of
// D_max(f) = D (METHOD.md §6), what a sweep over strokes repeats.
void MaxRateSolve(benchmark::State& state) {
  const auto env = TorqueEnvelope::Create(Stage(), {});
  const double half_angle = 0.5 * kStrokeM / Stage().MetresPerRadian();
  for (auto _ : state) {
    const AccelerationProfile profile(env->drive_acceleration(), env->speed_cap_rad_s());
    double hz = 0.25 / profile.TimeToAngle(half_angle);
    benchmark::DoNotOptimize(hz);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(MaxRateSolve)->Name("max_rate_solve/closed_form");

// The same solve by stepping RK4 (what MaxRateReference times).
void MaxRateSolveReference(benchmark::State& state) { MaxRateReference(state); }

// The same rate by stepping RK4 until half the stroke is covered.
void MaxRateReference(benchmark::State& state) {
  const auto env = TorqueEnvelope::Create(Stage(), {});
  const double stroke_rad = kStrokeM / Stage().MetresPerRadian();
  const double exact = PlanMaxRate(Stage(), {kStrokeM, Physical()})->cycle_hz;
  double rate = 0.0;
  for (auto _ : state) {
    rate = ReferenceMaxRate(*env, stroke_rad, kReferenceDtS);
    benchmark::DoNotOptimize(rate);
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["rel_error"] = std::fabs(rate - exact) / exact;
}
BENCHMARK(MaxRateReference)->Name("max_rate/reference");
BENCHMARK(MaxRateSolveReference)->Name("max_rate_solve/reference");

// Paper mode: the bracketed root solve over the paper's 50-step quarter.
void MaxRatePaper(benchmark::State& state) {
  const ServoOptions options;
  for (auto _ : state) {
    auto plan = PlanMaxRate(Stage(), {kStrokeM, options});
    benchmark::DoNotOptimize(plan);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(MaxRatePaper)->Name("max_rate_paper_mode");

// The max-trajectory quarter at 2 Hz, the part of a fixed-rate plan that
// has a closed form, against RK4 over the quarter.
void QuarterClosedForm(benchmark::State& state) {
  const auto env = TorqueEnvelope::Create(Stage(), {});
  for (auto _ : state) {
    const AccelerationProfile profile(env->drive_acceleration(), env->speed_cap_rad_s());
    auto s = profile.AtTime(0.125);
    benchmark::DoNotOptimize(s);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(QuarterClosedForm)->Name("max_trajectory_quarter/closed_form");

void QuarterReference(benchmark::State& state) {
  const auto env = TorqueEnvelope::Create(Stage(), {});
  const AccelerationProfile profile(env->drive_acceleration(), env->speed_cap_rad_s());
  const double exact = profile.AtTime(0.125).angle_rad;
  const int steps = static_cast<int>(0.125 / kReferenceDtS);
  double angle = 0.0;
  for (auto _ : state) {
    angle = ReferenceFromRest(*env, 0.125, steps).angle_rad;
    benchmark::DoNotOptimize(angle);
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["rel_error"] = std::fabs(angle - exact) / exact;
}
BENCHMARK(QuarterReference)->Name("max_trajectory_quarter/reference");

// A full fixed-rate plan at 200 nodes (the reference example), both modes.
void FixedRatePlan(benchmark::State& state) {
  FixedRateRequest request;
  request.options.mode = state.range(0) ? PlannerMode::kPhysical : PlannerMode::kPaper;
  for (auto _ : state) {
    auto plan = PlanFixedRate(Stage(), request);
    benchmark::DoNotOptimize(plan);
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(state.range(0) ? "physical" : "paper");
}
BENCHMARK(FixedRatePlan)->Name("fixed_rate_plan_200_nodes")->Arg(0)->Arg(1);

// Prediction of the achieved rate for the reference vendor settings.
void PredictClosedForm(benchmark::State& state) {
  const auto env = TorqueEnvelope::Create(Stage(), {});
  const VendorSettings vs{51200, 3000, 299880, 1, 0};
  const double stroke_rad = CountsToStroke(Stage(), vs.distance_counts) / Stage().MetresPerRadian();
  for (auto _ : state) {
    auto p = PredictVendorCycle(*env, stroke_rad, vs);
    benchmark::DoNotOptimize(p);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(PredictClosedForm)->Name("vendor_prediction/closed_form");

// The baseline of the drive timing's cost, in the same process: the same
// prediction with the overhead given (no model, no band), as before issue 11.
void PredictWithoutDriveTiming(benchmark::State& state) {
  const auto env = TorqueEnvelope::Create(Stage(), {});
  VendorSettings vs{51200, 3000, 299880, 1, 0};
  vs.timing.per_move_overhead_ms = 0.0;
  const double stroke_rad = CountsToStroke(Stage(), vs.distance_counts) / Stage().MetresPerRadian();
  for (auto _ : state) {
    auto p = PredictVendorCycle(*env, stroke_rad, vs);
    benchmark::DoNotOptimize(p);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(PredictWithoutDriveTiming)->Name("vendor_prediction/overhead_given_baseline");

void PredictReference(benchmark::State& state) {
  const auto env = TorqueEnvelope::Create(Stage(), {});
  const VendorSettings vs{51200, 3000, 299880, 1, 0};
  const double stroke_rad = CountsToStroke(Stage(), vs.distance_counts) / Stage().MetresPerRadian();
  const double exact = PredictVendorCycle(*env, stroke_rad, vs).move_time_s;
  double t = 0.0;
  for (auto _ : state) {
    t = ReferenceVendorMoveTime(*env, stroke_rad, vs, kVendorReferenceDtS);
    benchmark::DoNotOptimize(t);
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["rel_error"] = std::fabs(t - exact) / exact;
}
BENCHMARK(PredictReference)->Name("vendor_prediction/reference");

// A sweep grid: 1000 strokes x 100 loads = 10^5 max-rate solves (closed
// form); the reference runs a 10 x 10 corner of the same grid, and the
// ratio is per point.
std::vector<StageModel> Loads(int n) {
  std::vector<StageModel> stages;
  for (int i = 0; i < n; ++i) stages.push_back(ReferenceStage(LbToKg(80.0 * i / (n - 1))));
  return stages;
}

void SweepClosedForm(benchmark::State& state) {
  const std::vector<StageModel> stages = Loads(100);
  const ServoOptions options = Physical();
  for (auto _ : state) {
    double sum = 0.0;
    for (const StageModel& stage : stages) {
      for (int i = 0; i < 1000; ++i) {
        sum += PlanMaxRate(stage, {0.005 + 0.0001 * i, options})->cycle_hz;
      }
    }
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(state.iterations() * 100000);
}
BENCHMARK(SweepClosedForm)->Name("sweep_grid_1e5/closed_form")->Unit(benchmark::kMillisecond);

void SweepReference(benchmark::State& state) {
  const std::vector<StageModel> stages = Loads(10);
  for (auto _ : state) {
    double sum = 0.0;
    for (const StageModel& stage : stages) {
      const auto env = TorqueEnvelope::Create(stage, {});
      for (int i = 0; i < 10; ++i) {
        const double stroke = 0.005 + 0.01 * i;
        sum += ReferenceMaxRate(*env, stroke / stage.MetresPerRadian(), kReferenceDtS);
      }
    }
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(state.iterations() * 100);
}
BENCHMARK(SweepReference)->Name("sweep_grid_1e5/reference")->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace shuttle::planner

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  shuttle::bench::RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
