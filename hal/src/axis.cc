// The Axis front: state checks, limit checks and exception containment
// around the backend's Do*() methods.
#include "shuttle/hal/axis.h"

#include <chrono>
#include <cmath>
#include <exception>

#include "absl/strings/str_cat.h"

namespace shuttle::hal {
namespace {

// Runs a backend call, turning any exception into an absl::Status.
template <typename Fn>
absl::Status Contain(const char* what, Fn&& fn) {
  try {
    return fn();
  } catch (const std::exception& e) {
    return absl::InternalError(absl::StrCat(what, ": backend threw: ", e.what()));
  } catch (const char* message) {
    return absl::InternalError(absl::StrCat(what, ": backend threw: ", message));
  } catch (...) {
    return absl::InternalError(absl::StrCat(what, ": backend threw an unknown exception"));
  }
}

absl::Status RefuseMotionIn(const AxisStatus& status) {
  switch (status.state) {
    case AxisState::kReady:
      return absl::OkStatus();
    case AxisState::kMoving:
      return absl::AbortedError("the axis is busy: a motion is running");
    case AxisState::kDisabled:
      return absl::FailedPreconditionError("the axis is disabled: enable it first");
    case AxisState::kFaulted:
      return absl::FailedPreconditionError(
          absl::StrCat("the axis is faulted (", status.fault, "): clear it first"));
    case AxisState::kEStopped:
      return absl::FailedPreconditionError(
          absl::StrCat("the axis is e-stopped (", status.fault, "): clear the latch first"));
  }
  return absl::InternalError("unknown axis state");
}

}  // namespace

namespace {
int64_t SteadyNowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}
}  // namespace

Axis::Axis() : host_contact_ns_(SteadyNowNs()) {}

void Axis::KeepAlive() { host_contact_ns_.store(SteadyNowNs(), std::memory_order_relaxed); }

absl::Duration Axis::SinceHostContact() const {
  return absl::Nanoseconds(SteadyNowNs() - host_contact_ns_.load(std::memory_order_relaxed));
}

AxisDescription Axis::Describe() const { return DoDescribe(); }

absl::Status Axis::Enable() {
  std::lock_guard<std::mutex> lock(command_mutex_);
  const AxisStatus status = DoReadStatus();
  if (status.state == AxisState::kReady) return absl::OkStatus();
  if (status.state != AxisState::kDisabled) {
    return absl::FailedPreconditionError(
        absl::StrCat("cannot enable an axis that is ", AxisStateName(status.state),
                     status.fault.empty() ? "" : absl::StrCat(" (", status.fault, ")")));
  }
  return Contain("enable", [&] { return DoEnable(); });
}

absl::Status Axis::Disable() {
  std::lock_guard<std::mutex> lock(command_mutex_);
  const AxisStatus status = DoReadStatus();
  if (status.state == AxisState::kMoving) {
    return absl::AbortedError("the axis is moving: stop it before disabling");
  }
  if (status.state != AxisState::kReady) return absl::OkStatus();
  return Contain("disable", [&] { return DoDisable(); });
}

absl::Status Axis::StartMove(const VendorMove& move) {
  std::lock_guard<std::mutex> lock(command_mutex_);
  if (absl::Status s = ValidateVendorMove(DoDescribe(), move); !s.ok()) return s;
  if (absl::Status s = RefuseMotionIn(DoReadStatus()); !s.ok()) return s;
  KeepAlive();
  return Contain("start move", [&] { return DoStartMove(move); });
}

absl::Status Axis::StartTrajectory(const TrajectoryMove& move) {
  std::lock_guard<std::mutex> lock(command_mutex_);
  const AxisDescription axis = DoDescribe();
  if (!axis.capabilities.streamed_trajectories) {
    return absl::UnimplementedError(
        absl::StrCat("backend '", axis.backend, "' cannot follow streamed trajectories"));
  }
  if (!(std::isfinite(move.sample_period_s) && move.sample_period_s > 0.0) ||
      move.position_m.size() < 2 || move.cycles < 1) {
    return absl::InvalidArgumentError(
        "trajectory: needs a positive sample period, at least 2 positions and cycles >= 1");
  }
  for (size_t i = 0; i < move.position_m.size(); ++i) {
    const double x = move.position_m[i];
    if (!std::isfinite(x) || x < 0.0 || (axis.travel_m > 0.0 && x > axis.travel_m)) {
      return absl::OutOfRangeError(absl::StrCat("trajectory.position_m[", i, "] = ", x,
                                                ": outside the travel [0, ", axis.travel_m,
                                                "] m"));
    }
  }
  if (absl::Status s = RefuseMotionIn(DoReadStatus()); !s.ok()) return s;
  KeepAlive();
  return Contain("start trajectory", [&] { return DoStartTrajectory(move); });
}

absl::Status Axis::Stop(StopKind kind) {
  std::lock_guard<std::mutex> lock(command_mutex_);
  return Contain("stop", [&] { return DoStop(kind); });
}

absl::Status Axis::Clear() {
  std::lock_guard<std::mutex> lock(command_mutex_);
  const AxisStatus status = DoReadStatus();
  if (status.state != AxisState::kFaulted && status.state != AxisState::kEStopped) {
    return absl::OkStatus();
  }
  return Contain("clear", [&] { return DoClear(); });
}

AxisStatus Axis::ReadStatus() const {
  try {
    return DoReadStatus();
  } catch (...) {
    AxisStatus status;
    status.state = AxisState::kFaulted;
    status.alerts = kAlertLinkLost;
    status.fault = "reading the axis status threw";
    return status;
  }
}

size_t Axis::ReadTelemetry(std::vector<AxisSample>& out, size_t max_samples,
                           absl::Duration wait) {
  KeepAlive();
  try {
    return DoReadTelemetry(out, max_samples, wait);
  } catch (...) {
    return 0;
  }
}

absl::Status Axis::DoStartTrajectory(const TrajectoryMove&) {
  return absl::UnimplementedError("streamed trajectories are not supported by this backend");
}

const char* AxisStateName(AxisState state) {
  switch (state) {
    case AxisState::kDisabled: return "disabled";
    case AxisState::kReady: return "ready";
    case AxisState::kMoving: return "moving";
    case AxisState::kFaulted: return "faulted";
    case AxisState::kEStopped: return "e-stopped";
  }
  return "unknown";
}

const char* StopKindName(StopKind kind) {
  switch (kind) {
    case StopKind::kRamp: return "ramp";
    case StopKind::kAbrupt: return "abrupt";
    case StopKind::kEStop: return "e-stop";
  }
  return "unknown";
}

absl::Status ValidateVendorMove(const AxisDescription& axis, const VendorMove& move) {
  if (move.distance_counts <= 0) {
    return absl::InvalidArgumentError(
        absl::StrCat("distance_counts = ", move.distance_counts, ": must be > 0"));
  }
  if (!(std::isfinite(move.vel_limit_rpm) && move.vel_limit_rpm > 0.0 &&
        move.vel_limit_rpm <= axis.max_vel_limit_rpm)) {
    return absl::InvalidArgumentError(absl::StrCat("vel_limit_rpm = ", move.vel_limit_rpm,
                                                   ": must be in (0, ", axis.max_vel_limit_rpm,
                                                   "] rpm"));
  }
  if (!(std::isfinite(move.acc_limit_rpm_s) && move.acc_limit_rpm_s > 0.0 &&
        move.acc_limit_rpm_s <= axis.max_acc_limit_rpm_s)) {
    return absl::InvalidArgumentError(absl::StrCat("acc_limit_rpm_s = ", move.acc_limit_rpm_s,
                                                   ": must be in (0, ", axis.max_acc_limit_rpm_s,
                                                   "] rpm/s"));
  }
  if (!(std::isfinite(move.dwell_ms) && move.dwell_ms >= 0.0 && move.dwell_ms <= 60000.0)) {
    return absl::InvalidArgumentError(
        absl::StrCat("dwell_ms = ", move.dwell_ms, ": must be in [0, 60000] ms"));
  }
  if (move.cycles < 1 || move.cycles > 1000000) {
    return absl::InvalidArgumentError(
        absl::StrCat("cycles = ", move.cycles, ": must be in [1, 1000000]"));
  }
  const double stroke_m =
      static_cast<double>(move.distance_counts) * axis.lead_m / axis.encoder_counts_per_rev;
  if (axis.travel_m > 0.0 && stroke_m > axis.travel_m) {
    return absl::OutOfRangeError(absl::StrCat("distance_counts = ", move.distance_counts,
                                              ": a stroke of ", stroke_m,
                                              " m is past the travel of ", axis.travel_m, " m"));
  }
  return absl::OkStatus();
}

}  // namespace shuttle::hal
