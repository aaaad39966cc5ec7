// VirtualAxis on the accelerated clock: the state machine, the drive's
// protective behaviour (tracking-error shutdown, travel limits) and the
// faults injected by configuration; stops; telemetry without gaps.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "gtest/gtest.h"
#include "shuttle/hal/virtual/virtual_axis.h"
#include "shuttle/planner/units.h"
#include "virtual_test_support.h"

namespace shuttle::hal::virtual_stage {
namespace {

using testing::AcceleratedConfig;
using testing::DrainUntilEnd;
using testing::MakeEnabledAxis;
using testing::MoveOf;
using testing::RunMotion;
using testing::RunRecord;

// The reference settings over `stroke_m`.
VendorMove ReferenceMove(const VirtualAxisConfig& config, double stroke_m, int cycles) {
  return MoveOf(config, stroke_m, 3000.0, 299880.0, 1.0, cycles);
}

// Expects motion to be refused with FAILED_PRECONDITION until Clear(), and
// to work again after Clear() and Enable().
void ExpectLatchedUntilClear(VirtualAxis& axis, const VirtualAxisConfig& config) {
  const VendorMove small = MoveOf(config, 0.005, 500.0, 10000.0, 0.0, 1);
  EXPECT_EQ(axis.StartMove(small).code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_EQ(axis.Enable().code(), absl::StatusCode::kFailedPrecondition);
  ASSERT_TRUE(axis.Clear().ok());
  EXPECT_EQ(axis.ReadStatus().state, AxisState::kDisabled);
  EXPECT_TRUE(axis.ReadStatus().fault.empty());
  ASSERT_TRUE(axis.Enable().ok());
  const RunRecord again = RunMotion(axis, small);
  ASSERT_TRUE(again.ended);
  EXPECT_EQ(again.status.state, AxisState::kReady) << again.status.fault;
  EXPECT_EQ(again.status.completed_cycles, 1);
}

TEST(VirtualAxis, DescribesTheStageAndItsLimits) {
  const VirtualAxisConfig config = AcceleratedConfig();
  absl::StatusOr<std::unique_ptr<VirtualAxis>> axis = VirtualAxis::Create(config);
  ASSERT_TRUE(axis.ok()) << axis.status();
  const AxisDescription d = (*axis)->Describe();
  EXPECT_EQ(d.backend, "virtual");
  EXPECT_EQ(d.stage, "reference");
  EXPECT_EQ(d.encoder_counts_per_rev, 6400.0);
  EXPECT_EQ(d.lead_m, 0.005);
  EXPECT_EQ(d.travel_m, 0.30);
  EXPECT_EQ(d.max_vel_limit_rpm, 3000.0);
  EXPECT_NEAR(d.max_acc_limit_rpm_s, 10.0 * 299886.0, 10.0 * 100.0);
  EXPECT_EQ(d.servo_rate_hz, 10000.0);
  EXPECT_EQ((*axis)->ReadStatus().state, AxisState::kDisabled);
}

TEST(VirtualAxis, RefusesABadConfig) {
  VirtualAxisConfig config = AcceleratedConfig();
  config.servo_rate_hz = 10.0;
  EXPECT_EQ(VirtualAxis::Create(config).status().code(), absl::StatusCode::kInvalidArgument);
}

TEST(VirtualAxis, MotionNeedsAnEnabledAxis) {
  const VirtualAxisConfig config = AcceleratedConfig();
  auto axis = *VirtualAxis::Create(config);
  EXPECT_EQ(axis->StartMove(ReferenceMove(config, 0.01, 1)).code(),
            absl::StatusCode::kFailedPrecondition);
  ASSERT_TRUE(axis->Enable().ok());
  ASSERT_TRUE(axis->Disable().ok());
  EXPECT_EQ(axis->ReadStatus().state, AxisState::kDisabled);
}

TEST(VirtualAxis, InfeasibleCommandTripsTheTrackingShutdown) {
  const VirtualAxisConfig config = AcceleratedConfig();
  auto axis = MakeEnabledAxis(config);
  ASSERT_NE(axis, nullptr);
  // Ten times the acceleration the envelope gives at standstill.
  const VendorMove move =
      MoveOf(config, 0.10, 3000.0, axis->Describe().max_acc_limit_rpm_s, 1.0, 3);
  const RunRecord run = RunMotion(*axis, move);
  ASSERT_TRUE(run.ended);
  EXPECT_EQ(run.status.state, AxisState::kFaulted);
  EXPECT_NE(run.status.alerts & kAlertTrackingError, 0u);
  EXPECT_NE(run.status.fault.find("tracking"), std::string::npos) << run.status.fault;
  EXPECT_EQ(run.status.completed_cycles, 0);
  // The torque went off: the last samples coast with zero torque.
  ASSERT_FALSE(run.samples.empty());
  EXPECT_EQ(run.samples.back().torque_n_m, 0.0);
  EXPECT_NE(run.samples.back().alerts & kAlertTrackingError, 0u);
  ExpectLatchedUntilClear(*axis, config);
}

TEST(VirtualAxis, ReferenceSettingsDoNotTripTheDefaultTrackingLimit) {
  const VirtualAxisConfig config = AcceleratedConfig();
  auto axis = MakeEnabledAxis(config);
  ASSERT_NE(axis, nullptr);
  const RunRecord run = RunMotion(*axis, ReferenceMove(config, 0.10, 2));
  ASSERT_TRUE(run.ended);
  EXPECT_EQ(run.status.state, AxisState::kReady) << run.status.fault;
  EXPECT_EQ(run.status.completed_cycles, 2);
  bool saturated = false;
  for (const AxisSample& s : run.samples)
    saturated = saturated || (s.alerts & kAlertTorqueSaturated);
  EXPECT_TRUE(saturated);  // the envelope binds: the axis lags
}

TEST(VirtualAxis, LostLinkFaultsAndEndsTelemetry) {
  VirtualAxisConfig config = AcceleratedConfig();
  config.faults.lost_link_after_s = 0.05;
  auto axis = MakeEnabledAxis(config);
  ASSERT_NE(axis, nullptr);
  const RunRecord run = RunMotion(*axis, ReferenceMove(config, 0.04, 3));
  ASSERT_TRUE(run.ended);
  EXPECT_EQ(run.status.state, AxisState::kFaulted);
  EXPECT_NE(run.status.alerts & kAlertLinkLost, 0u);
  ASSERT_FALSE(run.samples.empty());
  EXPECT_LT(run.samples.back().time_s, 0.05);
  ExpectLatchedUntilClear(*axis, config);
}

TEST(VirtualAxis, EStopInputLatchesUntilClear) {
  VirtualAxisConfig config = AcceleratedConfig();
  config.faults.e_stop_after_s = 0.03;
  auto axis = MakeEnabledAxis(config);
  ASSERT_NE(axis, nullptr);
  const RunRecord run = RunMotion(*axis, ReferenceMove(config, 0.04, 3));
  ASSERT_TRUE(run.ended);
  EXPECT_EQ(run.status.state, AxisState::kEStopped);
  EXPECT_NE(run.status.alerts & kAlertEStop, 0u);
  EXPECT_FALSE(run.status.fault.empty());
  // It braked to rest and turned the torque off.
  ASSERT_FALSE(run.samples.empty());
  EXPECT_EQ(run.samples.back().torque_n_m, 0.0);
  EXPECT_NEAR(run.samples.back().velocity_m_s, 0.0, 1e-3);
  ExpectLatchedUntilClear(*axis, config);
}

TEST(VirtualAxis, ForcedTrackingShutdown) {
  VirtualAxisConfig config = AcceleratedConfig();
  config.faults.tracking_shutdown_after_s = 0.02;
  auto axis = MakeEnabledAxis(config);
  ASSERT_NE(axis, nullptr);
  const RunRecord run = RunMotion(*axis, ReferenceMove(config, 0.04, 3));
  ASSERT_TRUE(run.ended);
  EXPECT_EQ(run.status.state, AxisState::kFaulted);
  EXPECT_NE(run.status.alerts & kAlertTrackingError, 0u);
  EXPECT_NE(run.status.fault.find("injected"), std::string::npos) << run.status.fault;
  ExpectLatchedUntilClear(*axis, config);
}

// Reads `axis`'s telemetry into `samples` until `done` holds for the last one.
template <typename Pred>
void ReadUntil(Axis& axis, std::vector<AxisSample>& samples, Pred done) {
  while (samples.empty() || !done(samples.back())) {
    ASSERT_GT(axis.ReadTelemetry(samples, 1000, testing::kHangGuard), 0u);
  }
}

TEST(VirtualAxis, TravelLimitRefusedBeforeMotion) {
  VirtualAxisConfig config = AcceleratedConfig();
  config.telemetry_buffer_samples = 64;  // the motion waits for the reader
  auto axis = MakeEnabledAxis(config);
  ASSERT_NE(axis, nullptr);
  // Past the travel outright: refused by the Axis front, nothing moves.
  EXPECT_EQ(axis->StartMove(MoveOf(config, 0.31, 1000.0, 20000.0, 0.0, 1)).code(),
            absl::StatusCode::kOutOfRange);
  EXPECT_EQ(axis->ReadStatus().state, AxisState::kReady);
  // Stop halfway out a 0.2 m stroke: the axis stands at about 0.13 m.
  ASSERT_TRUE(axis->StartMove(MoveOf(config, 0.2, 3000.0, 100000.0, 0.0, 1)).ok());
  std::vector<AxisSample> samples;
  ReadUntil(*axis, samples, [](const AxisSample& s) { return s.position_m > 0.12; });
  ASSERT_TRUE(axis->Stop(StopKind::kRamp).ok());
  const AxisStatus stopped = axis->ReadStatus();
  ASSERT_EQ(stopped.state, AxisState::kReady);
  ASSERT_GT(stopped.last.position_m, 0.12);
  ASSERT_LT(stopped.last.position_m, 0.2);
  // A stroke within the travel from home but not from here: OUT_OF_RANGE,
  // and nothing moved.
  const absl::Status refused = axis->StartMove(MoveOf(config, 0.2, 1000.0, 20000.0, 0.0, 1));
  EXPECT_EQ(refused.code(), absl::StatusCode::kOutOfRange) << refused;
  const AxisStatus after = axis->ReadStatus();
  EXPECT_EQ(after.state, AxisState::kReady);
  EXPECT_EQ(after.last.position_m, stopped.last.position_m);
  EXPECT_EQ(after.last.time_s, stopped.last.time_s);
  // A stroke that fits still runs.
  const RunRecord run = RunMotion(*axis, MoveOf(config, 0.1, 1000.0, 20000.0, 0.0, 1));
  EXPECT_EQ(run.status.state, AxisState::kReady) << run.status.fault;
}

TEST(VirtualAxis, BusyAxisRefusesASecondMove) {
  VirtualAxisConfig config = AcceleratedConfig();
  config.telemetry_buffer_samples = 64;  // backpressure holds the motion until read
  auto axis = MakeEnabledAxis(config);
  ASSERT_NE(axis, nullptr);
  const VendorMove move = ReferenceMove(config, 0.04, 10);
  ASSERT_TRUE(axis->StartMove(move).ok());
  EXPECT_EQ(axis->ReadStatus().state, AxisState::kMoving);
  EXPECT_EQ(axis->StartMove(move).code(), absl::StatusCode::kAborted);
  EXPECT_EQ(axis->Disable().code(), absl::StatusCode::kAborted);
  ASSERT_TRUE(axis->Stop(StopKind::kAbrupt).ok());
  EXPECT_EQ(axis->ReadStatus().state, AxisState::kReady);
}

TEST(VirtualAxis, StopRampEndsReadyAndAtRest) {
  VirtualAxisConfig config = AcceleratedConfig();
  config.telemetry_buffer_samples = 64;  // the motion waits for the reader: still mid-stroke
  auto axis = MakeEnabledAxis(config);
  ASSERT_NE(axis, nullptr);
  ASSERT_TRUE(axis->StartMove(ReferenceMove(config, 0.10, 5)).ok());
  std::vector<AxisSample> samples;
  // Read until the axis is well into the first stroke, at speed.
  while (samples.empty() || samples.back().time_s < 0.15) {
    ASSERT_GT(axis->ReadTelemetry(samples, 1000, testing::kHangGuard), 0u);
  }
  EXPECT_GT(std::fabs(samples.back().velocity_m_s), 0.1);
  ASSERT_TRUE(axis->Stop(StopKind::kRamp).ok());
  const AxisStatus status = axis->ReadStatus();
  EXPECT_EQ(status.state, AxisState::kReady);
  EXPECT_EQ(status.alerts & (kAlertTrackingError | kAlertEStop), 0u);
  EXPECT_NEAR(status.last.velocity_m_s, 0.0, 2e-3);  // below ~25 rpm
  EXPECT_EQ(status.completed_cycles, 0);
  // It can move again.
  const RunRecord run = RunMotion(*axis, MoveOf(config, 0.01, 1000.0, 20000.0, 0.0, 1));
  EXPECT_EQ(run.status.state, AxisState::kReady) << run.status.fault;
}

TEST(VirtualAxis, StopRampTakesTheConfiguredDeceleration) {
  VirtualAxisConfig config = AcceleratedConfig();
  config.telemetry_buffer_samples = 200;  // holds the motion; keeps the whole ramp
  config.stop_decel_rpm_s = 50000.0;
  auto axis = MakeEnabledAxis(config);
  ASSERT_NE(axis, nullptr);
  // Cruise at 1000 rpm, then stop: 20 ms from 1000 rpm at 50,000 rpm/s.
  ASSERT_TRUE(axis->StartMove(MoveOf(config, 0.2, 1000.0, 20000.0, 0.0, 1)).ok());
  std::vector<AxisSample> samples;
  ReadUntil(*axis, samples, [](const AxisSample& s) { return s.time_s > 0.3; });
  ASSERT_TRUE(axis->Stop(StopKind::kRamp).ok());
  std::vector<AxisSample> tail;
  axis->ReadTelemetry(tail, 100000, absl::ZeroDuration());
  ASSERT_FALSE(tail.empty());
  const double m_per_rev = config.stage.screw.lead_m;
  const auto rpm = [&](const AxisSample& s) { return s.velocity_m_s / m_per_rev * 60.0; };
  // Times where the speed passes 800 and 200 rpm on the way down.
  double t800 = -1.0, t200 = -1.0;
  for (size_t i = 1; i < tail.size(); ++i) {
    if (t800 < 0.0 && rpm(tail[i - 1]) > 800.0 && rpm(tail[i]) <= 800.0) t800 = tail[i].time_s;
    if (t200 < 0.0 && rpm(tail[i - 1]) > 200.0 && rpm(tail[i]) <= 200.0) t200 = tail[i].time_s;
  }
  ASSERT_GT(t800, 0.0);
  ASSERT_GT(t200, t800);
  EXPECT_NEAR(600.0 / (t200 - t800), 50000.0, 5000.0);
  EXPECT_EQ(axis->ReadStatus().state, AxisState::kReady);
}

// Stops at rest, with nobody reading telemetry, on the accelerated clock
// whose full channel makes a running motion wait for its reader: each stop
// returns (a hang here is the defect: the test then times out).
TEST(VirtualAxis, StopsAtRestNeverWaitForAReader) {
  VirtualAxisConfig config = AcceleratedConfig();
  config.telemetry_buffer_samples = 16;  // the smallest channel the config takes
  auto axis = MakeEnabledAxis(config);
  ASSERT_NE(axis, nullptr);
  ASSERT_TRUE(axis->StartMove(ReferenceMove(config, 0.02, 1)).ok());
  ASSERT_TRUE(DrainUntilEnd(*axis).ended);
  for (int i = 0; i < 100; ++i) {
    ASSERT_TRUE(axis->Stop(i % 2 ? StopKind::kRamp : StopKind::kAbrupt).ok()) << i;
  }
  EXPECT_EQ(axis->ReadStatus().state, AxisState::kReady);
  ASSERT_TRUE(axis->StartMove(ReferenceMove(config, 0.02, 1)).ok());  // and moves again
  EXPECT_TRUE(DrainUntilEnd(*axis).ended);
}

TEST(VirtualAxis, StopEStopLatches) {
  VirtualAxisConfig config = AcceleratedConfig();
  config.telemetry_buffer_samples = 64;
  auto axis = MakeEnabledAxis(config);
  ASSERT_NE(axis, nullptr);
  ASSERT_TRUE(axis->StartMove(ReferenceMove(config, 0.04, 10)).ok());
  ASSERT_TRUE(axis->Stop(StopKind::kEStop).ok());
  const AxisStatus status = axis->ReadStatus();
  EXPECT_EQ(status.state, AxisState::kEStopped);
  EXPECT_NE(status.alerts & kAlertEStop, 0u);
  ExpectLatchedUntilClear(*axis, config);
  // An e-stop at rest latches too.
  ASSERT_TRUE(axis->Stop(StopKind::kEStop).ok());
  EXPECT_EQ(axis->ReadStatus().state, AxisState::kEStopped);
  ExpectLatchedUntilClear(*axis, config);
}

TEST(VirtualAxis, AcceleratedTelemetryHasNoGaps) {
  VirtualAxisConfig config = AcceleratedConfig();
  config.telemetry_buffer_samples = 100;  // far less than the run: backpressure
  auto axis = MakeEnabledAxis(config);
  ASSERT_NE(axis, nullptr);
  const RunRecord run = RunMotion(*axis, ReferenceMove(config, 0.03, 4));
  ASSERT_TRUE(run.ended);
  EXPECT_EQ(run.status.state, AxisState::kReady) << run.status.fault;
  EXPECT_EQ(run.status.telemetry_dropped, 0);
  ASSERT_GT(run.samples.size(), 1000u);
  EXPECT_EQ(run.samples.front().time_s, 0.0);
  const double period = 1.0 / config.telemetry_rate_hz;
  for (size_t i = 1; i < run.samples.size(); ++i) {
    ASSERT_NEAR(run.samples[i].time_s - run.samples[i - 1].time_s, period, 1e-9) << i;
  }
}

TEST(VirtualAxis, RealTimeDropsTheOldestWhenNobodyReads) {
  VirtualAxisConfig config;  // real-time clock
  config.telemetry_buffer_samples = 16;
  auto axis = MakeEnabledAxis(config);
  ASSERT_NE(axis, nullptr);
  ASSERT_TRUE(axis->StartMove(MoveOf(config, 0.005, 1000.0, 50000.0, 0.0, 1)).ok());
  ASSERT_TRUE(testing::WaitUntil([&] { return axis->ReadStatus().state != AxisState::kMoving; }));
  const AxisStatus status = axis->ReadStatus();
  EXPECT_EQ(status.state, AxisState::kReady) << status.fault;
  EXPECT_GT(status.telemetry_dropped, 0);
  std::vector<AxisSample> kept;
  EXPECT_EQ(axis->ReadTelemetry(kept, 100, absl::ZeroDuration()), 16u);
  // The newest are kept, in order, ending at the end of the motion.
  for (size_t i = 1; i < kept.size(); ++i) EXPECT_GT(kept[i].time_s, kept[i - 1].time_s);
}

TEST(VirtualAxis, DestructorStopsARunningMotion) {
  VirtualAxisConfig config;  // real-time: the motion would take seconds
  auto axis = MakeEnabledAxis(config);
  ASSERT_NE(axis, nullptr);
  ASSERT_TRUE(axis->StartMove(ReferenceMove(config, 0.10, 100)).ok());
  axis.reset();  // must ramp down and join without hanging
  SUCCEED();
}

TEST(VirtualAxis, SensorNoiseKeepsTheAxisWorking) {
  VirtualAxisConfig config = AcceleratedConfig();
  config.faults.position_noise_counts = 5.0;
  config.faults.seed = 11;
  auto axis = MakeEnabledAxis(config);
  ASSERT_NE(axis, nullptr);
  const RunRecord run = RunMotion(*axis, ReferenceMove(config, 0.04, 3));
  ASSERT_TRUE(run.ended);
  EXPECT_EQ(run.status.state, AxisState::kReady) << run.status.fault;
  EXPECT_EQ(run.status.completed_cycles, 3);
}


// A real-time axis whose host stops reading telemetry ramps to a stop by
// itself within the watchdog period (plus the ramp) and faults; a host that
// keeps reading is never tripped.
TEST(VirtualAxis, SilentHostTripsTheHostWatchdog) {
  VirtualAxisConfig config = AcceleratedConfig();
  config.clock = ClockMode::kRealTime;
  config.host_watchdog_ms = 100.0;
  auto axis = MakeEnabledAxis(config);
  ASSERT_NE(axis, nullptr);
  ASSERT_TRUE(axis->StartMove(ReferenceMove(config, 0.04, 1000)).ok());  // minutes of motion
  const absl::Time start = absl::Now();
  // The host polls the status but reads no telemetry. The fault latches
  // when the watchdog fires; the ramp to rest follows.
  while (axis->ReadStatus().state == AxisState::kMoving && absl::Now() - start < absl::Seconds(5)) {
    absl::SleepFor(absl::Milliseconds(2));
  }
  const double tripped_ms = absl::ToDoubleMilliseconds(absl::Now() - start);
  while (std::fabs(axis->ReadStatus().last.velocity_m_s) >= 1e-3 &&
         absl::Now() - start < absl::Seconds(5)) {
    absl::SleepFor(absl::Milliseconds(2));
  }
  const double stopped_ms = absl::ToDoubleMilliseconds(absl::Now() - start);
  std::printf("host watchdog 100 ms: tripped after %.0f ms, at rest after %.0f ms\n", tripped_ms,
              stopped_ms);
  const AxisStatus status = axis->ReadStatus();
  EXPECT_EQ(status.state, AxisState::kFaulted) << status.fault;
  EXPECT_NE(status.alerts & kAlertHostWatchdog, 0u);
  EXPECT_NE(status.fault.find("host watchdog"), std::string::npos) << status.fault;
  EXPECT_GE(tripped_ms, 100.0);
  EXPECT_LT(stopped_ms, 1000.0);
  EXPECT_LT(std::fabs(status.last.velocity_m_s), 1e-3);  // ramped to rest
  ExpectLatchedUntilClear(*axis, config);
}

TEST(VirtualAxis, HostThatReadsTelemetryKeepsTheWatchdogQuiet) {
  VirtualAxisConfig config = AcceleratedConfig();
  config.clock = ClockMode::kRealTime;
  config.host_watchdog_ms = 100.0;
  auto axis = MakeEnabledAxis(config);
  ASSERT_NE(axis, nullptr);
  const RunRecord run = RunMotion(*axis, ReferenceMove(config, 0.04, 2));
  ASSERT_TRUE(run.ended);
  EXPECT_EQ(run.status.state, AxisState::kReady) << run.status.fault;
  EXPECT_EQ(run.status.completed_cycles, 2);
}

TEST(VirtualAxis, HostWatchdogIsValidated) {
  VirtualAxisConfig config = AcceleratedConfig();
  config.host_watchdog_ms = 5.0;
  EXPECT_EQ(VirtualAxis::Create(config).status().code(), absl::StatusCode::kInvalidArgument);
  config.host_watchdog_ms = 0.0;  // off
  EXPECT_TRUE(VirtualAxis::Create(config).ok());
}

}  // namespace
}  // namespace shuttle::hal::virtual_stage

namespace shuttle::hal::virtual_stage {
namespace {

// [N m] The mean |torque| of a motion's cruise (|velocity| above 90 % of its peak).
double CruiseTorque(const testing::RunRecord& run) {
  double peak = 0.0;
  for (const AxisSample& s : run.samples) peak = std::max(peak, std::fabs(s.velocity_m_s));
  double sum = 0.0;
  int n = 0;
  for (const AxisSample& s : run.samples) {
    if (std::fabs(s.velocity_m_s) > 0.9 * peak) sum += std::fabs(s.torque_n_m), ++n;
  }
  return n > 0 ? sum / n : 0.0;
}

// A wearing stage (issue 24, item 4): its Coulomb friction rises by the
// configured amount per 1,000 cycles over the axis's life, across motions,
// and the torque the servo needs in the cruise rises with it (the settings
// the CLI plans for 4 cm at 2 Hz).
TEST(VirtualAxis, AWearingStageNeedsMoreTorqueAsItsCyclesAddUp) {
  VirtualAxisConfig config = testing::AcceleratedConfig();
  config.faults.wear_coulomb_n_m_per_1000_cycles = 1.0;
  std::unique_ptr<VirtualAxis> axis = testing::MakeEnabledAxis(config);
  const VendorMove one = testing::MoveOf(config, 0.04, 2394.0, 67435.0, 1.0, 1);
  const double fresh = CruiseTorque(testing::RunMotion(*axis, one));
  const testing::RunRecord worn_in =
      testing::RunMotion(*axis, testing::MoveOf(config, 0.04, 2394.0, 67435.0, 1.0, 49));
  ASSERT_EQ(worn_in.status.completed_cycles, 49) << worn_in.status.fault;
  const double worn = CruiseTorque(testing::RunMotion(*axis, one));
  std::printf("cruise torque: %.4f N m fresh, %.4f N m after 50 cycles (wear 1 N m per "
              "1,000)\n", fresh, worn);
  // Within 20 %: the servo supplies the new friction through a lag it
  // builds over each cruise (no integral action), so its mean falls a little short.
  EXPECT_NEAR(worn - fresh, 0.05, 0.01);
}

TEST(VirtualAxis, AWearRateOutOfRangeIsRefused) {
  VirtualAxisConfig config = testing::AcceleratedConfig();
  config.faults.wear_coulomb_n_m_per_1000_cycles = -0.1;
  EXPECT_NE(config.Validate().message().find("faults.wear_coulomb_n_m_per_1000_cycles"),
            std::string::npos)
      << config.Validate();
  config.faults.wear_coulomb_n_m_per_1000_cycles = 0.0;
  config.faults.wear_viscous_n_m_s_per_rad_per_1000_cycles = NAN;
  EXPECT_FALSE(config.Validate().ok());
}

}  // namespace
}  // namespace shuttle::hal::virtual_stage
