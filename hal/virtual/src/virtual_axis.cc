// The virtual axis: the state machine, the simulation thread and its clock,
// and the telemetry ring with its two full-ring policies.
#include "shuttle/hal/virtual/virtual_axis.h"

#include <algorithm>
#include <cmath>
#include <system_error>
#include <utility>

#include "absl/strings/str_cat.h"
#include "shuttle/base/status_macros.h"

namespace shuttle::hal::virtual_stage {
namespace {

using Clock = std::chrono::steady_clock;

// [s] Simulated time per chunk: the pacing step of kRealTime, the locking
// step of kAccelerated.
constexpr double kRealTimeChunkS = 1e-3;
constexpr double kAcceleratedChunkS = 10e-3;
// How far kRealTime may fall behind the wall clock before it gives up
// catching up and re-bases its origin.
constexpr Clock::duration kMaxLag = std::chrono::milliseconds(50);

// Returns `d` as a chrono duration, clamped to [0, 24 h].
Clock::duration ToClock(absl::Duration d) {
  const absl::Duration clamped = std::clamp(d, absl::ZeroDuration(), absl::Hours(24));
  return std::chrono::duration_cast<Clock::duration>(absl::ToChronoNanoseconds(clamped));
}

int TicksPerChunk(const VirtualAxisConfig& config) {
  const double chunk_s =
      config.clock == ClockMode::kRealTime ? kRealTimeChunkS : kAcceleratedChunkS;
  return std::max(1, static_cast<int>(std::lround(chunk_s * config.servo_rate_hz)));
}

}  // namespace

absl::StatusOr<std::unique_ptr<VirtualAxis>> VirtualAxis::Create(const VirtualAxisConfig& config) {
  SHUTTLE_ASSIGN_OR_RETURN(std::unique_ptr<StageSimulator> sim, StageSimulator::Create(config));
  std::unique_ptr<VirtualAxis> axis(new VirtualAxis(config, std::move(sim)));
  try {
    axis->thread_ = std::thread([a = axis.get()] { a->Run(); });
  } catch (const std::system_error& e) {
    return absl::ResourceExhaustedError(
        absl::StrCat("virtual axis: cannot start the simulation thread: ", e.what()));
  }
  return axis;
}

VirtualAxis::VirtualAxis(const VirtualAxisConfig& config, std::unique_ptr<StageSimulator> sim)
    : config_(config),
      sim_(std::move(sim)),
      ticks_per_chunk_(TicksPerChunk(config)),
      staged_(static_cast<size_t>(ticks_per_chunk_) + 1),
      last_(sim_->sample()),
      ring_(config.telemetry_buffer_samples) {}

VirtualAxis::~VirtualAxis() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    shutdown_ = true;
    if (active_) {
      stop_pending_ = StopKind::kRamp;
      stopping_ = true;
    }
  }
  wake_sim_.notify_all();
  if (thread_.joinable()) thread_.join();
}

double VirtualAxis::simulated_time_s() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return static_cast<double>(ticks_run_) / config_.servo_rate_hz;
}

AxisDescription VirtualAxis::DoDescribe() const {
  AxisDescription d;
  d.name = config_.axis_name;
  d.backend = kVirtualBackendName;
  d.stage = config_.stage.name;
  d.capabilities.vendor_moves = true;
  d.capabilities.streamed_trajectories = false;
  d.capabilities.paced_by_reader = config_.clock == ClockMode::kAccelerated;
  d.encoder_counts_per_rev = config_.stage.motor.encoder_counts_per_rev;
  d.lead_m = config_.stage.screw.lead_m;
  d.travel_m = config_.stage.travel_m;
  d.max_vel_limit_rpm = sim_->max_vel_limit_rpm();
  d.max_acc_limit_rpm_s = sim_->max_acc_limit_rpm_s();
  d.servo_rate_hz = config_.servo_rate_hz;
  d.tracking_limit_counts = config_.tracking_limit_counts;
  d.drive_timing = {config_.ras_delay_ms, config_.move_done_verify_ms,
                    config_.in_range_window_counts, "configured (virtual stage)"};
  return d;
}

absl::Status VirtualAxis::DoEnable() {
  std::unique_lock<std::mutex> lock(mutex_);
  idle_cv_.wait(lock, [this] { return !active_; });
  if (state_ != AxisState::kDisabled) {
    return absl::FailedPreconditionError(
        absl::StrCat("cannot enable an axis that is ", AxisStateName(state_)));
  }
  sim_->Enable();
  state_ = AxisState::kReady;
  alerts_ = kAlertNone;
  fault_.clear();
  return absl::OkStatus();
}

absl::Status VirtualAxis::DoDisable() {
  std::unique_lock<std::mutex> lock(mutex_);
  idle_cv_.wait(lock, [this] { return !active_; });
  sim_->Disable();
  if (state_ == AxisState::kReady) state_ = AxisState::kDisabled;
  return absl::OkStatus();
}

absl::Status VirtualAxis::DoStartMove(const VendorMove& move) {
  std::unique_lock<std::mutex> lock(mutex_);
  if (active_ || state_ == AxisState::kMoving) {
    return absl::AbortedError("the axis is busy: a motion is running");
  }
  if (state_ != AxisState::kReady) {
    return absl::FailedPreconditionError(
        absl::StrCat("the axis is ", AxisStateName(state_), ": it cannot move"));
  }
  SHUTTLE_RETURN_IF_ERROR(sim_->StartSequence(move));
  ring_.Clear();
  state_ = AxisState::kMoving;
  alerts_ = kAlertNone;
  completed_cycles_ = 0;
  stopping_ = false;
  stop_pending_.reset();
  last_ = sim_->sample();
  active_ = true;
  wake_sim_.notify_all();
  return absl::OkStatus();
}

absl::Status VirtualAxis::DoStop(StopKind kind) {
  std::unique_lock<std::mutex> lock(mutex_);
  if (kind == StopKind::kEStop) {
    EnterFaultLocked(AxisState::kEStopped, kAlertEStop, "e-stop requested");
  }
  if (active_) {
    stop_pending_ = kind;
    stopping_ = true;
    wake_sim_.notify_all();
    idle_cv_.wait(lock, [this] { return !active_; });
  } else {
    sim_->Stop(kind);
    RunUntilIdleLocked(lock);
  }
  if (state_ == AxisState::kMoving) state_ = AxisState::kReady;
  return absl::OkStatus();
}

absl::Status VirtualAxis::DoClear() {
  std::unique_lock<std::mutex> lock(mutex_);
  idle_cv_.wait(lock, [this] { return !active_; });
  if (state_ != AxisState::kFaulted && state_ != AxisState::kEStopped) return absl::OkStatus();
  sim_->ClearFault();
  sim_->Disable();
  state_ = AxisState::kDisabled;
  alerts_ = kAlertNone;
  fault_.clear();
  return absl::OkStatus();
}

AxisStatus VirtualAxis::DoReadStatus() const {
  std::lock_guard<std::mutex> lock(mutex_);
  AxisStatus status;
  status.state = state_;
  status.alerts = alerts_ | (active_ ? last_.alerts & kAlertTorqueSaturated : kAlertNone);
  status.fault = fault_;
  status.last = last_;
  status.completed_cycles = completed_cycles_;
  status.telemetry_dropped = ring_.dropped();
  return status;
}

size_t VirtualAxis::DoReadTelemetry(std::vector<AxisSample>& out, size_t max_samples,
                                    absl::Duration wait) {
  if (max_samples == 0) return 0;
  std::unique_lock<std::mutex> lock(mutex_);
  telemetry_cv_.wait_for(lock, ToClock(wait), [this] { return !ring_.empty() || !active_; });
  const size_t n = ring_.Drain(out, max_samples);
  if (n > 0) wake_sim_.notify_all();
  return n;
}

void VirtualAxis::RunUntilIdleLocked(std::unique_lock<std::mutex>& lock) {
  if (!sim_->busy()) return;
  stopping_ = true;
  active_ = true;
  wake_sim_.notify_all();
  idle_cv_.wait(lock, [this] { return !active_; });
}

void VirtualAxis::EnterFaultLocked(AxisState state, uint32_t alerts, const std::string& reason) {
  alerts_ |= alerts;
  if (state_ == AxisState::kEStopped && state != AxisState::kEStopped) return;
  if (state_ == state) return;  // the first reason stays
  state_ = state;
  fault_ = reason;
}

void VirtualAxis::CheckHostWatchdogLocked() {
  if (config_.host_watchdog_ms <= 0.0 || stopping_ || stop_pending_.has_value()) return;
  const absl::Duration silent = SinceHostContact();
  if (silent <= absl::Milliseconds(config_.host_watchdog_ms)) return;
  EnterFaultLocked(AxisState::kFaulted, kAlertHostWatchdog,
                   absl::StrCat("host watchdog: no telemetry read for ",
                                absl::ToInt64Milliseconds(silent), " ms (limit ",
                                config_.host_watchdog_ms, " ms), so the axis ramped to a stop"));
  stop_pending_ = StopKind::kRamp;
  stopping_ = true;
}

void VirtualAxis::TakeFaultLocked() {
  if (sim_->fault_count() == faults_seen_) return;
  faults_seen_ = sim_->fault_count();
  const SimFault& f = sim_->fault();
  EnterFaultLocked(FaultState(f.kind), FaultAlert(f.kind),
                   DescribeFault(f, config_.tracking_limit_counts, config_.stage.travel_m));
}

void VirtualAxis::PublishLocked(size_t n, std::unique_lock<std::mutex>& lock) {
  const bool wait_for_reader = config_.clock == ClockMode::kAccelerated;
  for (size_t i = 0; i < n; ++i) {
    if (wait_for_reader && ring_.full() && !stopping_ && !shutdown_) {
      telemetry_cv_.notify_all();
      wake_sim_.wait(lock, [this] {
        return !ring_.full() || stopping_ || shutdown_ || stop_pending_.has_value();
      });
    }
    if (!ring_.Push(staged_[i])) ring_.PushOverwrite(staged_[i]);
    last_ = staged_[i];
  }
  if (n > 0) telemetry_cv_.notify_all();
}

void VirtualAxis::Run() {
  const double dt_s = 1.0 / config_.servo_rate_hz;
  const bool real_time = config_.clock == ClockMode::kRealTime;
  std::unique_lock<std::mutex> lock(mutex_);
  bool was_active = false;
  Clock::time_point origin;
  int64_t ticks_since_origin = 0;
  while (true) {
    wake_sim_.wait(lock, [this] { return shutdown_ || active_; });
    if (!active_) break;  // shut down while idle
    if (!was_active) {
      origin = Clock::now();
      ticks_since_origin = 0;
      was_active = true;
    }
    if (stop_pending_) {
      sim_->Stop(*stop_pending_);
      stop_pending_.reset();
    }

    // One chunk of ticks, without the lock (commands only post requests
    // while active_). Stops early at a new fault so that it is seen at once.
    const int64_t faults_before = sim_->fault_count();
    lock.unlock();
    size_t n = 0;
    int ticks = 0;
    while (ticks < ticks_per_chunk_ && sim_->busy()) {
      sim_->Tick();
      ++ticks;
      if (sim_->sample_due()) staged_[n++] = sim_->sample();
      if (sim_->fault_count() != faults_before) break;
    }
    lock.lock();

    ticks_run_ += ticks;
    ticks_since_origin += ticks;
    TakeFaultLocked();
    if (real_time) CheckHostWatchdogLocked();
    PublishLocked(n, lock);
    completed_cycles_ = sim_->completed_cycles();
    if (!sim_->busy()) {
      active_ = false;
      stopping_ = false;
      was_active = false;
      if (state_ == AxisState::kMoving) state_ = AxisState::kReady;
      if (n == 0) last_ = sim_->sample();
      telemetry_cv_.notify_all();
      idle_cv_.notify_all();
      continue;
    }
    if (real_time) {
      const Clock::time_point due =
          origin + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(
                       static_cast<double>(ticks_since_origin) * dt_s));
      const Clock::time_point now = Clock::now();
      if (now - due > kMaxLag) {
        // Fell far behind (a slow machine): re-base rather than burst.
        origin = now - (due - origin);
      } else if (due > now) {
        lock.unlock();
        std::this_thread::sleep_until(due);
        lock.lock();
      }
    }
  }
}

}  // namespace shuttle::hal::virtual_stage
