// shuttle-reference-report: plans the paper's reference case with the
// planner and prints it (the main job until shuttled serves it over gRPC).
#include <cstdio>

#include "shuttle/planner/full_planner.h"
#include "shuttle/planner/reference_stage.h"
#include "shuttle/planner/servo_planner.h"

int main() {
  using namespace shuttle::planner;
  const StageModel stage = ReferenceStage();
  std::printf("reference stage: I_eff = %.4e kg m^2, motor %s\n", stage.EffectiveInertia(),
              stage.motor.name.c_str());

  const auto plan = PlanFixedRate(stage, FixedRateRequest{});
  if (!plan.ok()) {
    std::fprintf(stderr, "plan failed: %s\n", plan.status().ToString().c_str());
    return 1;
  }
  std::printf("trapezoid 4 cm at 2 Hz, paper mode: branch %s (%s)\n", BranchName(plan->branch),
              plan->branch_reason.c_str());
  std::printf("  achieved stroke %.2f cm, drift %.3f mm after one cycle\n",
              plan->achieved_stroke_m * 100, plan->end_position_drift_m * 1e3);

  std::printf("\n stroke   max rate (paper)  max rate (physical)  predicted with vendor settings\n");
  for (double stroke_cm : {1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 5.0, 7.5, 10.0}) {
    ServoOptions paper, physical;
    physical.planner.mode = PlannerMode::kPhysical;
    const auto a = PlanMaxRate(stage, stroke_cm / 100, paper);
    const auto b = PlanMaxRate(stage, stroke_cm / 100, physical);
    if (!a.ok() || !b.ok()) return 1;
    std::printf("%5.1f cm   %8.3f Hz      %8.3f Hz           %8.3f Hz (%lld counts, %.0f rpm, %.0f rpm/s)\n",
                stroke_cm, a->cycle_hz, b->cycle_hz, a->prediction.predicted_cycle_hz,
                static_cast<long long>(a->vendor_settings.distance_counts),
                a->vendor_settings.vel_limit_rpm, a->vendor_settings.acc_limit_rpm_s);
  }
  return 0;
}
