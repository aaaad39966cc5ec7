// Shared helpers of the virtual-stage tests.
#include "virtual_test_support.h"

#include <chrono>
#include <thread>

#include "gtest/gtest.h"
#include "shuttle/planner/vendor.h"

namespace shuttle::hal::virtual_stage::testing {

VirtualAxisConfig AcceleratedConfig() {
  VirtualAxisConfig config;
  config.clock = ClockMode::kAccelerated;
  return config;
}

std::unique_ptr<VirtualAxis> MakeEnabledAxis(const VirtualAxisConfig& config) {
  absl::StatusOr<std::unique_ptr<VirtualAxis>> axis = VirtualAxis::Create(config);
  EXPECT_TRUE(axis.ok()) << axis.status();
  if (!axis.ok()) return nullptr;
  const absl::Status enabled = (*axis)->Enable();
  EXPECT_TRUE(enabled.ok()) << enabled;
  return *std::move(axis);
}

VendorMove MoveOf(const VirtualAxisConfig& config, double stroke_m, double vel_rpm,
                  double acc_rpm_s, double dwell_ms, int cycles) {
  VendorMove move;
  move.distance_counts = planner::StrokeToCounts(config.stage, stroke_m);
  move.vel_limit_rpm = vel_rpm;
  move.acc_limit_rpm_s = acc_rpm_s;
  move.dwell_ms = dwell_ms;
  move.cycles = cycles;
  return move;
}

RunRecord DrainUntilEnd(Axis& axis) {
  RunRecord record;
  const auto start = std::chrono::steady_clock::now();
  const auto deadline = start + absl::ToChronoNanoseconds(kHangGuard);
  while (std::chrono::steady_clock::now() < deadline) {
    const size_t n = axis.ReadTelemetry(record.samples, 100000, absl::Milliseconds(200));
    if (n > 0) continue;
    const AxisStatus status = axis.ReadStatus();
    if (status.state != AxisState::kMoving) {
      // One last drain: the motion may have ended with samples left.
      if (axis.ReadTelemetry(record.samples, 100000, absl::ZeroDuration()) > 0) continue;
      record.ended = true;
      break;
    }
  }
  record.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  record.status = axis.ReadStatus();
  return record;
}

RunRecord RunMotion(Axis& axis, const VendorMove& move) {
  const absl::Status started = axis.StartMove(move);
  EXPECT_TRUE(started.ok()) << started;
  if (!started.ok()) return RunRecord{};
  return DrainUntilEnd(axis);
}

bool WaitUntil(const std::function<bool()>& condition) {
  const auto deadline = std::chrono::steady_clock::now() + absl::ToChronoNanoseconds(kHangGuard);
  while (std::chrono::steady_clock::now() < deadline) {
    if (condition()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return condition();
}

}  // namespace shuttle::hal::virtual_stage::testing
