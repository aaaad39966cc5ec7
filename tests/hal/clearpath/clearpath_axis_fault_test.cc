// Tests of ClearPathAxis under drive faults injected into the fake: alerts
// (tracking shutdown, travel limit, e-stop input), a lost link, a move that
// never reports done, and thrown errors of every kind, none of which may
// escape the axis.
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "axis_test_support.h"
#include "fake_clearpath_node.h"
#include "gtest/gtest.h"
#include "shuttle/hal/clearpath/clearpath_axis.h"
#include "shuttle/hal/clearpath/clearpath_error.h"

namespace shuttle::hal::clearpath::testing {
namespace {

bool Contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// An enabled axis over a fake drive whose moves never report done unless
// the test says otherwise.
class FaultTest : public ::testing::Test {
 protected:
  void SetUp() override {
    drive_ = std::make_shared<FakeDrive>();
    axis_ = MakeAxis(drive_, config_);
    ASSERT_NE(axis_, nullptr);
    ASSERT_TRUE(axis_->Enable().ok());
  }

  // Starts a long motion and waits for its first move.
  void StartLongMotion() {
    drive_->SetNeverDone(true);
    ASSERT_TRUE(axis_->StartMove(TestMove(100)).ok());
    ASSERT_TRUE(WaitUntil([&] { return drive_->move_count() >= 1; }));
  }

  // Waits for the axis to reach `state`; returns its status.
  AxisStatus WaitForState(AxisState state) {
    EXPECT_TRUE(WaitUntil([&] { return axis_->ReadStatus().state == state; }))
        << "still " << AxisStateName(axis_->ReadStatus().state);
    return axis_->ReadStatus();
  }

  // Checks that motion is refused until Clear(), then that Clear, Enable and
  // a move work again.
  void ExpectRefusedUntilClear() {
    EXPECT_EQ(axis_->StartMove(TestMove(1)).code(), absl::StatusCode::kFailedPrecondition);
    EXPECT_EQ(axis_->Enable().code(), absl::StatusCode::kFailedPrecondition);
    ASSERT_TRUE(axis_->Clear().ok()) << axis_->ReadStatus().fault;
    EXPECT_EQ(axis_->ReadStatus().state, AxisState::kDisabled);
    EXPECT_FALSE(drive_->enable_request());
    drive_->SetNeverDone(false);
    ASSERT_TRUE(axis_->Enable().ok());
    ASSERT_TRUE(axis_->StartMove(TestMove(1)).ok());
    ASSERT_TRUE(WaitForMotionEnd(*axis_));
    EXPECT_EQ(axis_->ReadStatus().state, AxisState::kReady) << axis_->ReadStatus().fault;
  }

  ClearPathAxisConfig config_ = TestConfig();
  std::shared_ptr<FakeDrive> drive_;
  std::unique_ptr<ClearPathAxis> axis_;
};

TEST_F(FaultTest, TrackingShutdownDuringMotionFaults) {
  StartLongMotion();
  drive_->InjectTrackingShutdown();
  const AxisStatus status = WaitForState(AxisState::kFaulted);
  EXPECT_NE(status.alerts & kAlertTrackingError, 0u);
  EXPECT_TRUE(Contains(status.fault, "tracking error")) << status.fault;
  ExpectRefusedUntilClear();
}

TEST_F(FaultTest, TrackingShutdownThatPersistsKeepsTheFault) {
  StartLongMotion();
  drive_->SetAlertsSticky(true);
  drive_->InjectTrackingShutdown();
  WaitForState(AxisState::kFaulted);
  const absl::Status cleared = axis_->Clear();
  EXPECT_EQ(cleared.code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_TRUE(Contains(std::string(cleared.message()), "alerts remain")) << cleared;
  EXPECT_EQ(axis_->ReadStatus().state, AxisState::kFaulted);
  drive_->SetAlertsSticky(false);
  ExpectRefusedUntilClear();
}

TEST_F(FaultTest, TravelLimitDuringMotionFaults) {
  StartLongMotion();
  drive_->InjectTravelLimit();
  const AxisStatus status = WaitForState(AxisState::kFaulted);
  EXPECT_NE(status.alerts & kAlertTravelLimit, 0u);
  ExpectRefusedUntilClear();
}

TEST_F(FaultTest, EStopInputDuringMotionEStops) {
  StartLongMotion();
  drive_->InjectEStopInput();
  const AxisStatus status = WaitForState(AxisState::kEStopped);
  EXPECT_NE(status.alerts & kAlertEStop, 0u);
  EXPECT_TRUE(Contains(status.fault, "e-stop")) << status.fault;
  ExpectRefusedUntilClear();
}

TEST_F(FaultTest, EStopInputWhileIdleShowsInTheStatus) {
  drive_->InjectEStopInput();
  const AxisStatus status = WaitForState(AxisState::kEStopped);
  EXPECT_NE(status.alerts & kAlertEStop, 0u);
  ExpectRefusedUntilClear();
}

TEST_F(FaultTest, AlertPresentAtStartRefusesTheMove) {
  drive_->InjectTravelLimit();
  // Whether the idle refresh or StartMove sees it first, motion is refused.
  EXPECT_EQ(axis_->StartMove(TestMove(1)).code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_EQ(drive_->move_count(), 0u);
  EXPECT_EQ(axis_->ReadStatus().state, AxisState::kFaulted);
  ExpectRefusedUntilClear();
}

TEST_F(FaultTest, LinkLostDuringMotionFaultsUntilTheLinkIsBack) {
  StartLongMotion();
  drive_->SetLinkLost(true);
  const AxisStatus status = WaitForState(AxisState::kFaulted);
  EXPECT_NE(status.alerts & kAlertLinkLost, 0u);
  EXPECT_TRUE(Contains(status.fault, "0x80040008")) << status.fault;
  EXPECT_EQ(axis_->StartMove(TestMove(1)).code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_EQ(axis_->Clear().code(), absl::StatusCode::kUnavailable);
  EXPECT_EQ(axis_->ReadStatus().state, AxisState::kFaulted);
  drive_->SetLinkLost(false);
  ExpectRefusedUntilClear();
}

TEST_F(FaultTest, LinkLostWhileIdleShowsInTheStatus) {
  drive_->SetLinkLost(true);
  const AxisStatus status = WaitForState(AxisState::kFaulted);
  EXPECT_NE(status.alerts & kAlertLinkLost, 0u);
  drive_->SetLinkLost(false);
  ExpectRefusedUntilClear();
}

TEST_F(FaultTest, StopWithTheLinkLostReportsUnavailableAndStillLatchesAnEStop) {
  drive_->SetLinkLost(true);
  EXPECT_EQ(axis_->Stop(StopKind::kEStop).code(), absl::StatusCode::kUnavailable);
  const AxisStatus status = axis_->ReadStatus();
  EXPECT_EQ(status.state, AxisState::kEStopped);
  EXPECT_NE(status.alerts & kAlertLinkLost, 0u);
  EXPECT_NE(status.alerts & kAlertEStop, 0u);
  drive_->SetLinkLost(false);
  ExpectRefusedUntilClear();
}

TEST_F(FaultTest, AMoveThatNeverReportsDoneTimesOut) {
  axis_.reset();
  config_.move_done_timeout_margin_ms = 20.0;
  axis_ = MakeAxis(drive_, config_);
  ASSERT_NE(axis_, nullptr);
  ASSERT_TRUE(axis_->Enable().ok());
  drive_->SetNeverDone(true);
  ASSERT_TRUE(axis_->StartMove(TestMove(2)).ok());
  const AxisStatus status = WaitForState(AxisState::kFaulted);
  EXPECT_TRUE(Contains(status.fault, "move 1 of 4")) << status.fault;
  EXPECT_TRUE(Contains(status.fault, "did not report done")) << status.fault;
  EXPECT_EQ(drive_->move_count(), 1u);
  ASSERT_FALSE(drive_->stops().empty());
  EXPECT_EQ(drive_->stops().back(), ClearPathStopCode::kAbrupt);
  ExpectRefusedUntilClear();
}

// Every kind of thrown error, in every place the axis calls the node, ends
// up as a status or a state, never as an exception out of the axis.
struct ThrowCase {
  const char* name;
  InjectedThrow what;
  const char* expected_in_message;
};

// Prints a case by its name in test output.
void PrintTo(const ThrowCase& c, std::ostream* os) { *os << c.name; }

class ThrowTest : public FaultTest, public ::testing::WithParamInterface<ThrowCase> {};

TEST_P(ThrowTest, DuringMotionTheAxisFaults) {
  StartLongMotion();
  drive_->ThrowOnNext(NodeMethod::kRead, GetParam().what);
  const AxisStatus status = WaitForState(AxisState::kFaulted);
  EXPECT_TRUE(Contains(status.fault, GetParam().expected_in_message)) << status.fault;
  ExpectRefusedUntilClear();
}

TEST_P(ThrowTest, StartingAMoveInTheSequenceFaults) {
  drive_->ThrowOnNext(NodeMethod::kStartRelativeMove, GetParam().what);
  ASSERT_TRUE(axis_->StartMove(TestMove(2)).ok());
  const AxisStatus status = WaitForState(AxisState::kFaulted);
  EXPECT_TRUE(Contains(status.fault, "start move 1")) << status.fault;
  EXPECT_EQ(drive_->move_count(), 0u);
  ExpectRefusedUntilClear();
}

TEST_P(ThrowTest, CommandsReturnAStatus) {
  drive_->ThrowOnNext(NodeMethod::kSetMoveLimits, GetParam().what);
  const absl::Status start = axis_->StartMove(TestMove(1));
  EXPECT_FALSE(start.ok());
  EXPECT_TRUE(Contains(std::string(start.message()), GetParam().expected_in_message)) << start;
  EXPECT_EQ(drive_->move_count(), 0u);
  EXPECT_EQ(axis_->ReadStatus().state, AxisState::kReady);

  // A stop that failed faults the axis (issue 23: it is not known to be at
  // rest); Clear asks the drive again.
  drive_->ThrowOnNext(NodeMethod::kStop, GetParam().what);
  EXPECT_FALSE(axis_->Stop(StopKind::kRamp).ok());
  EXPECT_EQ(axis_->ReadStatus().state, AxisState::kFaulted);
  ASSERT_TRUE(axis_->Clear().ok());
  ASSERT_TRUE(axis_->Enable().ok());

  drive_->ThrowOnNext(NodeMethod::kSetEnableRequest, GetParam().what);
  EXPECT_FALSE(axis_->Disable().ok());

  std::vector<AxisSample> samples;
  EXPECT_EQ(axis_->ReadTelemetry(samples, 10, absl::ZeroDuration()), 0u);
}

TEST_P(ThrowTest, EnableReturnsAStatusAndDropsTheRequest) {
  ASSERT_TRUE(axis_->Disable().ok());
  drive_->ThrowOnNext(NodeMethod::kIsReady, GetParam().what);
  EXPECT_FALSE(axis_->Enable().ok());
  EXPECT_EQ(axis_->ReadStatus().state, AxisState::kDisabled);
  EXPECT_FALSE(drive_->enable_request());
  ASSERT_TRUE(axis_->Enable().ok());
}

INSTANTIATE_TEST_SUITE_P(
    AllThrowKinds, ThrowTest,
    ::testing::Values(
        ThrowCase{"DriveErrorOther", {ThrowKind::kDriveError, 0x80040999}, "0x80040999"},
        ThrowCase{"DriveErrorBadArgument",
                  {ThrowKind::kDriveError, sfnd_error::kParamRange},
                  "0x80040009"},
        ThrowCase{"CString", {ThrowKind::kCString, 0}, "injected const char*"},
        ThrowCase{"StdException", {ThrowKind::kStdException, 0}, "injected std::exception"}),
    [](const ::testing::TestParamInfo<ThrowCase>& info) { return info.param.name; });

TEST_F(FaultTest, DriveErrorCodesMapToStatusCodes) {
  drive_->ThrowOnNext(NodeMethod::kSetMoveLimits,
                      {ThrowKind::kDriveError, sfnd_error::kParamRange});
  EXPECT_EQ(axis_->StartMove(TestMove(1)).code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(axis_->ReadStatus().state, AxisState::kReady);

  drive_->ThrowOnNext(NodeMethod::kMoveDurationMs,
                      {ThrowKind::kDriveError, sfnd_error::kNodeInMotion});
  EXPECT_EQ(axis_->StartMove(TestMove(1)).code(), absl::StatusCode::kAborted);
  EXPECT_EQ(axis_->ReadStatus().state, AxisState::kReady);

  drive_->ThrowOnNext(NodeMethod::kMoveDurationMs,
                      {ThrowKind::kDriveError, sfnd_error::kResponseTimeout});
  EXPECT_EQ(axis_->StartMove(TestMove(1)).code(), absl::StatusCode::kUnavailable);
  EXPECT_EQ(axis_->ReadStatus().state, AxisState::kFaulted);
  EXPECT_NE(axis_->ReadStatus().alerts & kAlertLinkLost, 0u);
  ExpectRefusedUntilClear();
}

TEST_F(FaultTest, DriveRefusingAMoveAsEStoppedEStops) {
  drive_->ThrowOnNext(NodeMethod::kStartRelativeMove,
                      {ThrowKind::kDriveError, sfnd_error::kMoveEStopped});
  ASSERT_TRUE(axis_->StartMove(TestMove(1)).ok());
  WaitForState(AxisState::kEStopped);
  ExpectRefusedUntilClear();
}

}  // namespace
}  // namespace shuttle::hal::clearpath::testing
