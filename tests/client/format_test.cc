// Tables (text, CSV) and proto formatting: JSON field names, sweep headers.
#include "cli/format.h"

#include <gmock/gmock.h>
#include <google/protobuf/util/json_util.h>
#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

#include "absl/strings/str_split.h"
#include "cli/sweep_writer.h"
#include "cli/table.h"

namespace shuttle::cli {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using ::testing::StartsWith;

TEST(Table, TextAlignsColumns) {
  Table table;
  table.columns = {"a", "long_name"};
  table.AddRow({std::string("xyz"), 1.5});
  table.AddRow({std::string("q"), int64_t{42}});
  EXPECT_EQ(RenderText(table),
            "a    long_name\n"
            "xyz  1.5\n"
            "q    42\n");
}

TEST(Table, KeyValueForOneRow) {
  Table table;
  table.columns = {"branch", "cycle_hz"};
  table.AddRow({std::string("max_trajectory"), 2.6934210987});
  EXPECT_EQ(RenderKeyValue(table),
            "branch    max_trajectory\n"
            "cycle_hz  2.69342\n");
}

TEST(Table, CsvQuotesAndKeepsExactNumbers) {
  Table table;
  table.columns = {"name", "value"};
  table.AddRow({std::string("a,b"), 0.1 + 0.2});
  table.AddRow({std::string("say \"hi\""), 2.0});
  EXPECT_EQ(RenderCsv(table),
            "name,value\n"
            "\"a,b\",0.30000000000000004\n"
            "\"say \"\"hi\"\"\",2\n");
}

TEST(Table, AddRowPadsShortRows) {
  Table table;
  table.columns = {"a", "b", "c"};
  table.AddRow({std::string("x")});
  ASSERT_EQ(table.rows.front().size(), 3u);
  EXPECT_EQ(RenderCsv(table), "a,b,c\nx,,\n");
}

TEST(Table, MergeTakesTheUnionOfColumns) {
  Table a;
  a.columns = {"target", "x"};
  a.AddRow({std::string("t1"), 1.0});
  Table b;
  b.columns = {"target", "y"};
  b.AddRow({std::string("t2"), 2.0});
  const Table merged = MergeTables(a, b);
  EXPECT_EQ(RenderCsv(merged), "target,x,y\nt1,1,\nt2,,2\n");
}

v1::PlanResponse MaxRatePlan() {
  v1::PlanResponse plan;
  plan.set_branch(v1::BRANCH_MAX_TRAJECTORY);
  plan.set_mode(v1::PLANNER_MODE_PAPER);
  plan.set_stroke_m(0.04);
  plan.set_cycle_hz(2.69);
  plan.set_predicted_cycle_hz(2.61);
  plan.mutable_vendor_settings()->set_distance_counts(25600);
  plan.mutable_vendor_settings()->set_vel_limit_rpm(3000.0);
  plan.mutable_vendor_settings()->set_acc_limit_rpm_s(299880.0);
  return plan;
}

TEST(MessageJson, UsesProtoFieldNamesAndPrintsDefaults) {
  const std::string json = MessageJson(MaxRatePlan());
  EXPECT_THAT(json, HasSubstr("\"cycle_hz\": 2.69"));
  EXPECT_THAT(json, HasSubstr("\"stroke_m\": 0.04"));
  EXPECT_THAT(json, HasSubstr("\"predicted_cycle_hz\": 2.61"));
  EXPECT_THAT(json, HasSubstr("\"vendor_settings\": {"));
  EXPECT_THAT(json, HasSubstr("\"vel_limit_rpm\": 3000"));
  EXPECT_THAT(json, HasSubstr("\"acc_limit_rpm_s\": 299880"));
  EXPECT_THAT(json, HasSubstr("\"distance_counts\": \"25600\""));  // int64 as proto3 JSON
  EXPECT_THAT(json, HasSubstr("\"stroke_shortfall_m\": 0"));  // a default, printed all the same
  // A field with presence that does not apply (a fixed rate's) is left out.
  EXPECT_THAT(json, Not(HasSubstr("capped_nodes")));
  EXPECT_THAT(json, Not(HasSubstr("cycleHz")));
  EXPECT_THAT(json, StartsWith("{"));
  EXPECT_NE(json.back(), '\n');
  // It is exactly the message: it reads back without ignoring unknown fields.
  v1::PlanResponse back;
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(json, &back).ok());
  EXPECT_EQ(back.vendor_settings().distance_counts(), 25600);
}

TEST(MessageJson, ArrayOfMessagesAndCompactForm) {
  v1::SweepPoint a;
  a.set_index(0);
  v1::SweepPoint b;
  b.set_index(1);
  const std::string json = MessageJsonArray(std::vector<v1::SweepPoint>{a, b}, false);
  EXPECT_THAT(json, StartsWith("[{\"index\":\"0\""));
  EXPECT_THAT(json, HasSubstr("},{\"index\":\"1\""));
  EXPECT_EQ(MessageJsonArray(std::vector<v1::SweepPoint>{}), "[]");
}

TEST(JsonString, Escapes) { EXPECT_EQ(JsonString("a\"b\\c\nd\x01"), "\"a\\\"b\\\\c\\nd\\u0001\""); }

TEST(PlanTable, FieldsPerBranch) {
  Table table = PlanTable(MaxRatePlan());
  EXPECT_GE(table.ColumnIndex("trajectory"), 0);  // what the trajectory_* columns describe
  EXPECT_GE(table.ColumnIndex("trajectory_cycle_hz"), 0);
  EXPECT_GE(table.ColumnIndex("distance_counts"), 0);
  EXPECT_LT(table.ColumnIndex("trajectory_rms_motor_torque_n_m"), 0);  // fixed rate only
  v1::PlanResponse fixed = MaxRatePlan();
  fixed.set_branch(v1::BRANCH_MAX_TO_REAL);
  table = PlanTable(fixed);
  EXPECT_GE(table.ColumnIndex("trajectory_rms_motor_torque_n_m"), 0);
  EXPECT_GE(table.ColumnIndex("end_position_drift_m"), 0);
}

TEST(TrajectoryTable, DesiredColumnsWhenPresent) {
  v1::PlanResponse plan;
  for (int i = 0; i < 3; ++i) {
    plan.mutable_trajectory()->add_time_s(i);
    plan.mutable_trajectory()->add_position_m(i * 0.01);
  }
  Table table = TrajectoryTable(plan);
  EXPECT_EQ(table.rows.size(), 3u);
  EXPECT_LT(table.ColumnIndex("desired_position_m"), 0);
  for (int i = 0; i < 3; ++i) plan.mutable_desired()->add_time_s(i);
  table = TrajectoryTable(plan);
  EXPECT_GE(table.ColumnIndex("desired_position_m"), 0);
  EXPECT_THAT(RenderCsv(table), StartsWith("time_s,position_m,velocity_m_s,"));
}

TEST(SweepTable, HeaderHoldsStrokeLoadRateAndMeasuredWhenExecuted) {
  v1::SweepPoint point;
  point.set_index(3);
  point.set_stroke_m(0.02);
  point.set_load_kg(18.14);
  point.set_cycle_hz(3.5);
  point.set_error("beyond the travel, at 0.4 m");
  v1::SweepRequest request;
  const std::string planned = RenderCsv(SweepTable({point}, SweepColumnsFor(request)));
  EXPECT_THAT(planned, HasSubstr("stroke_m,load_kg,cycle_hz"));
  EXPECT_THAT(planned, HasSubstr("predicted_cycle_hz"));
  EXPECT_THAT(planned, Not(HasSubstr("measured_cycle_hz")));
  EXPECT_THAT(planned, HasSubstr("\"beyond the travel, at 0.4 m\""));
  request.set_execute(true);
  const std::string executed = RenderCsv(SweepTable({point}, SweepColumnsFor(request)));
  EXPECT_THAT(executed,
              HasSubstr("stroke_m,load_kg,cycle_hz,predicted_cycle_hz,measured_cycle_hz"));
}

// The streaming writer renders rows as the table does: its CSV is
// RenderCsv(SweepTable(...)) byte for byte, whatever the columns and cells.
TEST(SweepRowWriter, CsvIsTheTablesCsvAndTextKeepsTheColumns) {
  std::vector<v1::SweepPoint> points(3);
  points[0].set_index(0);
  points[0].set_motor("m, with a comma");
  points[0].set_profile("vendor_trapezoid");
  points[0].set_stroke_m(0.1 + 0.2);  // shortest round trip: 0.30000000000000004
  points[0].set_cycle_hz(1.0 / 3.0);
  points[0].mutable_vendor_settings()->set_distance_counts(51200);
  points[0].mutable_binding()->set_limit(v1::LIMIT_SPEED_CAP);
  points[0].set_thermal_continuous(true);
  points[1].set_index(1);
  points[1].set_error("say \"no\"\nand stop");
  points[1].set_thermal_time_allowed_s(110.5);
  points[1].set_executed(true);
  points[1].set_run_id("run-1");
  points[2].set_index(18446744073709551615u);
  points[2].set_load_kg(-0.0);
  points[2].set_measured_cycle_hz(1e-300);
  for (const bool execute : {false, true}) {
    for (const double rate : {0.0, 2.0}) {
      for (const bool paper_only : {false, true}) {
        v1::SweepRequest request;
        request.set_execute(execute);
        request.set_cycle_hz(rate);
        request.set_paper_columns_only(paper_only);
        const SweepColumns layout = SweepColumnsFor(request);
        std::ostringstream csv;
        SweepRowWriter writer(OutputFormat::kCsv, layout, &csv);
        for (const v1::SweepPoint& p : points) writer.Write(p);
        writer.Finish(true);
        EXPECT_EQ(csv.str(), RenderCsv(SweepTable(points, layout)));
        EXPECT_EQ(writer.rows(), 3u);
      }
    }
  }
  v1::SweepRequest request;
  std::ostringstream text;
  SweepRowWriter writer(OutputFormat::kText, SweepColumnsFor(request), &text);
  writer.Write(points[0]);
  writer.Finish(true);
  const std::vector<std::string> lines = absl::StrSplit(text.str(), '\n', absl::SkipEmpty());
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[1].find("51200"), lines[0].find("distance_counts")) << text.str();
  std::ostringstream empty;
  SweepRowWriter none(OutputFormat::kCsv, SweepColumnsFor(request), &empty);
  none.Finish(true);
  EXPECT_THAT(empty.str(), StartsWith("index,motor,profile,stroke_m"));
}

TEST(OtherTables, OneRowEach) {
  v1::StageDescription stage;
  stage.set_axis("axis0");
  stage.add_motors("m1");
  stage.add_motors("m2");
  Table table = StageTable(stage);
  ASSERT_EQ(table.rows.size(), 1u);
  EXPECT_EQ(table.rows[0][table.ColumnIndex("motors")].Text(), "m1 m2");
  EXPECT_EQ(table.rows[0][table.ColumnIndex("load_kg")].Text(), "");  // unset optional

  v1::ExecuteSummary summary;
  summary.set_stop_reason(v1::STOP_REASON_COMPLETED);
  summary.set_measured_cycle_hz(2.5);
  table = ExecuteSummaryTable(summary);
  EXPECT_THAT(RenderCsv(table), HasSubstr("measured_cycle_hz,predicted_cycle_hz"));

  v1::Run run;
  run.set_run_id("r1");
  run.add_telemetry()->set_time_s(0.5);
  EXPECT_EQ(RunsTable({run}).rows.size(), 1u);
  EXPECT_EQ(TelemetryTable(run).rows.size(), 1u);
}

}  // namespace
}  // namespace shuttle::cli
