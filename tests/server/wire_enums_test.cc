// The wire's enums: their readable labels (shuttle/wire/enum_label.h), the
// core-to-wire mappings of the conversion layer, how a stop reason becomes a
// gRPC status (from the alert bits, not the fault's text), and the run
// states' stored text.
#include <cctype>
#include <string>

#include "conversion.h"
#include "execution.h"
#include "gtest/gtest.h"
#include "run_store.h"
#include "shuttle/v1/execute.pb.h"
#include "shuttle/v1/runs.pb.h"
#include "shuttle/wire/enum_label.h"

namespace shuttle::server {
namespace {

using wire::EnumLabel;

TEST(WireEnums, LabelsDropTheTypePrefixAndLowerCase) {
  EXPECT_EQ(EnumLabel(v1::STOP_REASON_COMPLETED), "completed");
  EXPECT_EQ(EnumLabel(v1::AXIS_STATE_ESTOPPED), "estopped");
  EXPECT_EQ(EnumLabel(v1::LIMIT_TORQUE_ENVELOPE), "torque_envelope");
  EXPECT_EQ(EnumLabel(v1::BRANCH_MAX_TO_REAL), "max_to_real");
  EXPECT_EQ(EnumLabel(v1::PLANNER_MODE_PAPER), "paper");
  EXPECT_EQ(EnumLabel(v1::RECOMMENDATION_KIND_TARGET_RATE), "target_rate");
  EXPECT_EQ(EnumLabel(v1::RUN_STATE_UNSPECIFIED), "unspecified");
  EXPECT_EQ(EnumLabel(static_cast<v1::RunState>(99)), "unknown(99)");
}

TEST(WireEnums, EveryValueHasItsTypesPrefixAndALabelThatFindsItAgain) {
  for (const google::protobuf::EnumDescriptor* type :
       {v1::StopReason_descriptor(), v1::AxisState_descriptor(), v1::RunState_descriptor(),
        v1::Limit_descriptor(), v1::Branch_descriptor(), v1::PlannerMode_descriptor(),
        v1::RecommendationKind_descriptor()}) {
    for (int i = 0; i < type->value_count(); ++i) {
      const google::protobuf::EnumValueDescriptor* value = type->value(i);
      const std::string label = wire::EnumLabel(type, value->number());
      // NAME = <TYPE_PREFIX>_<LABEL upper-cased>, with a non-empty prefix.
      std::string upper = label;
      for (char& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
      const std::string& name = value->name();
      ASSERT_GT(name.size(), upper.size() + 1) << name;
      EXPECT_EQ(name.substr(name.size() - upper.size()), upper) << name;
      EXPECT_EQ(name[name.size() - upper.size() - 1], '_') << name;
      EXPECT_EQ(wire::EnumValueOfLabel(type, label), value) << label;
    }
  }
  EXPECT_EQ(wire::EnumValueOfLabel(v1::RunState_descriptor(), "no-such-state"), nullptr);
  EXPECT_EQ(wire::EnumLabels(v1::PlannerMode_descriptor()), "paper, physical");
}

TEST(WireEnums, EveryCoreValueMapsToAWireValue) {
  for (hal::AxisState s :
       {hal::AxisState::kDisabled, hal::AxisState::kReady, hal::AxisState::kMoving,
        hal::AxisState::kFaulted, hal::AxisState::kEStopped}) {
    EXPECT_NE(ToWire(s), v1::AXIS_STATE_UNSPECIFIED) << hal::AxisStateName(s);
  }
  EXPECT_EQ(ToWire(hal::AxisState::kEStopped), v1::AXIS_STATE_ESTOPPED);
  for (planner::Limit l :
       {planner::Limit::kNone, planner::Limit::kTorqueEnvelope, planner::Limit::kTorqueFloor,
        planner::Limit::kSpeedCap, planner::Limit::kAccelerationLimit,
        planner::Limit::kVelocityLimit, planner::Limit::kThermal, planner::Limit::kTravel}) {
    EXPECT_EQ(EnumLabel(ToWire(l)), planner::LimitName(l));  // the planner's names, kept
  }
  for (planner::Branch b : {planner::Branch::kRealTorque, planner::Branch::kMaxToReal}) {
    EXPECT_EQ(EnumLabel(ToWire(b)), planner::BranchName(b));
  }
  EXPECT_EQ(ToWire(planner::PlannerMode::kPhysical), v1::PLANNER_MODE_PHYSICAL);
}

TEST(WireEnums, ALinkLostFaultIsUnavailableByItsAlertBitWhateverItsText) {
  v1::ExecuteSummary summary;
  summary.set_stop_reason(v1::STOP_REASON_FAULT);
  summary.set_detail("the drive stopped answering");  // no "link" in it
  summary.set_alerts(v1::ALERT_BIT_LINK_LOST);
  EXPECT_TRUE(absl::IsUnavailable(StatusOfSummary(summary)));
  summary.set_detail("link budget exceeded");  // "link", but a tracking fault
  summary.set_alerts(v1::ALERT_BIT_TRACKING_ERROR);
  EXPECT_TRUE(absl::IsFailedPrecondition(StatusOfSummary(summary)));
  summary.set_stop_reason(v1::STOP_REASON_COMPLETED);
  EXPECT_TRUE(StatusOfSummary(summary).ok());
  summary.set_record_error("disk full");
  EXPECT_TRUE(absl::IsUnavailable(StatusOfSummary(summary)));
  summary.set_stop_reason(v1::STOP_REASON_UNSPECIFIED);
  EXPECT_TRUE(absl::IsInternal(StatusOfSummary(summary)));
}

TEST(WireEnums, RunStatesAreStoredAsTheTextEarlierVersionsWrote) {
  for (int n = 1; n <= 7; ++n) {
    const auto state = static_cast<v1::RunState>(n);
    EXPECT_EQ(RunStateText(state), EnumLabel(state));
    EXPECT_EQ(RunStateFromText(RunStateText(state)), state);
  }
  EXPECT_EQ(RunStateFromText("e-stopped"), v1::RUN_STATE_UNSPECIFIED);
  EXPECT_TRUE(ValidateRunStateFilter(v1::RUN_STATE_UNSPECIFIED).ok());
  EXPECT_TRUE(ValidateRunStateFilter(v1::RUN_STATE_INTERRUPTED).ok());
  EXPECT_TRUE(absl::IsInvalidArgument(ValidateRunStateFilter(99)));
}

}  // namespace
}  // namespace shuttle::server
