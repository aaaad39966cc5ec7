// Reproduces the paper's published numbers with the reference stage
// (METHOD.md §3 and §4; shared/data/reference).
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "absl/strings/numbers.h"
#include "absl/strings/str_split.h"
#include "gtest/gtest.h"
#include "shuttle/planner/full_planner.h"
#include "shuttle/planner/reference_stage.h"
#include "shuttle/planner/servo_planner.h"
#include "shuttle/planner/units.h"
#include "test_support.h"

namespace shuttle::planner {
namespace {

using testing::NearRelative;

struct Table2Row {
  double stroke_cm, simulated_hz;
  int64_t counts;
  double acc_limit_rpm_s, vel_limit_rpm;
};

std::vector<Table2Row> ReadTable2() {
  std::ifstream in(std::string(SHUTTLE_TEST_DATA_DIR) + "/table2_simulated.csv");
  std::vector<Table2Row> rows;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line.rfind("stroke_cm", 0) == 0) continue;
    std::vector<std::string> cells = absl::StrSplit(line, ',');
    Table2Row r{};
    if (cells.size() != 5 || !absl::SimpleAtod(cells[0], &r.stroke_cm) ||
        !absl::SimpleAtod(cells[1], &r.simulated_hz) || !absl::SimpleAtoi(cells[2], &r.counts) ||
        !absl::SimpleAtod(cells[3], &r.acc_limit_rpm_s) ||
        !absl::SimpleAtod(cells[4], &r.vel_limit_rpm)) {
      ADD_FAILURE() << "bad row: " << line;
      continue;
    }
    rows.push_back(r);
  }
  return rows;
}

TEST(Reproduction, ReferenceInertiaMatchesPaper) {
  const StageModel stage = ReferenceStage();
  EXPECT_TRUE(NearRelative(stage.EffectiveInertia(), 1.8e-4, 1e-3));
  EXPECT_TRUE(NearRelative(stage.screw.Inertia(), 2.067e-5, 3e-3));
  EXPECT_TRUE(NearRelative(stage.PlatformInertia(), 1.267e-6, 1e-3));
}

TEST(Reproduction, PaperModeReproducesEveryRowOfTable2) {
  const std::vector<Table2Row> rows = ReadTable2();
  ASSERT_EQ(rows.size(), 9u);
  const StageModel stage = ReferenceStage();
  ServoOptions options;  // paper mode, 200 nodes, peak torque, friction on
  for (const Table2Row& row : rows) {
    const absl::StatusOr<ServoPlan> plan = PlanMaxRate(stage, {row.stroke_cm / 100.0, options});
    ASSERT_TRUE(plan.ok()) << plan.status();
    EXPECT_TRUE(NearRelative(plan->cycle_hz, row.simulated_hz, 0.02))
        << "stroke " << row.stroke_cm << " cm";
    EXPECT_EQ(plan->vendor_settings.distance_counts, row.counts);
    EXPECT_EQ(plan->vendor_settings.vel_limit_rpm, row.vel_limit_rpm);
    EXPECT_TRUE(NearRelative(plan->vendor_settings.acc_limit_rpm_s, row.acc_limit_rpm_s, 2e-3));
    std::cout << "stroke " << row.stroke_cm << " cm: " << plan->cycle_hz << " Hz (paper "
              << row.simulated_hz << "), predicted with vendor settings "
              << plan->prediction.predicted_cycle_hz << " Hz\n";
  }
}

TEST(Reproduction, FourCmTwoHzTrapezoidTakesTheRealTorqueBranch) {
  const StageModel stage = ReferenceStage();
  FixedRateRequest request;  // trapezoidal, 0.125 ramps, 4 cm, 2 Hz, paper mode, 200 nodes
  const absl::StatusOr<FixedRatePlan> plan = PlanFixedRate(stage, request);
  ASSERT_TRUE(plan.ok()) << plan.status();
  EXPECT_EQ(plan->branch, Branch::kRealTorque) << plan->branch_reason;
  EXPECT_TRUE(NearRelative(plan->desired_peak_rpm, 2560.0, 1e-9));
  EXPECT_LT(plan->desired_peak_rpm, 3000.0);
  EXPECT_GT(plan->max_trajectory_peak_rpm, plan->desired_peak_rpm);
  // The real torque stays inside the symmetric envelope at every node.
  const double inertia = stage.EffectiveInertia();
  (void)inertia;
  const auto envelope = TorqueEnvelope::Create(stage, request.options.envelope);
  ASSERT_TRUE(envelope.ok());
  for (Eigen::Index k = 0; k < plan->real.size(); ++k) {
    const double w = plan->desired.velocity_m_s[k] / stage.MetresPerRadian();
    EXPECT_LE(std::fabs(plan->real.net_torque_n_m[k]), envelope->DriveTorque(w) * (1 + 1e-12))
        << "node " << k;
  }
  EXPECT_GT(plan->capped_nodes, 0);
  // Report, do not assert, the paper's 3.6 cm: our curve is an estimate.
  std::cout << "achieved stroke " << plan->achieved_stroke_m * 100 << " cm, drift "
            << plan->end_position_drift_m * 1e3 << " mm and " << plan->end_velocity_drift_m_s * 1e3
            << " mm/s after one cycle; " << plan->capped_nodes << " capped nodes\n";
  EXPECT_GT(plan->achieved_stroke_m, 0.03);
  EXPECT_LT(plan->achieved_stroke_m, 0.05);
}

}  // namespace
}  // namespace shuttle::planner
