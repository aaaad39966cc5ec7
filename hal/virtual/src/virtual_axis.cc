// The virtual axis: the simulation thread and its clock, reporting to the
// Axis state machine.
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

TelemetryChannelOptions TelemetryFor(const VirtualAxisConfig& config) {
  return {config.telemetry_buffer_samples, config.clock == ClockMode::kAccelerated
                                               ? TelemetryOverflow::kBackpressure
                                               : TelemetryOverflow::kDropOldest};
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
    : Axis(TelemetryFor(config)),
      config_(config),
      sim_(std::move(sim)),
      ticks_per_chunk_(TicksPerChunk(config)),
      staged_(static_cast<size_t>(ticks_per_chunk_) + 1) {
  ReportReading(sim_->sample());
}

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
  ReleaseTelemetryWaits();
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
  sim_->Enable();
  return absl::OkStatus();
}

absl::Status VirtualAxis::DoDisable() {
  std::unique_lock<std::mutex> lock(mutex_);
  idle_cv_.wait(lock, [this] { return !active_; });
  sim_->Disable();
  return absl::OkStatus();
}

absl::Status VirtualAxis::DoStartMove(const VendorMove& move) {
  std::unique_lock<std::mutex> lock(mutex_);
  // A stop's coast or ramp may still run down: wait for rest first.
  idle_cv_.wait(lock, [this] { return !active_; });
  SHUTTLE_RETURN_IF_ERROR(sim_->StartSequence(move));
  stopping_ = false;
  stop_pending_.reset();
  ReportReading(sim_->sample());
  active_ = true;
  wake_sim_.notify_all();
  return absl::OkStatus();
}

absl::Status VirtualAxis::DoStop(StopKind kind) {
  std::unique_lock<std::mutex> lock(mutex_);
  if (active_) {
    stop_pending_ = kind;
    stopping_ = true;
    wake_sim_.notify_all();
    ReleaseTelemetryWaits();  // the stop is pending: the rest runs down the ramp
    idle_cv_.wait(lock, [this] { return !active_; });
  } else {
    sim_->Stop(kind);
    RunUntilIdleLocked(lock);
  }
  return absl::OkStatus();
}

absl::Status VirtualAxis::DoClear() {
  std::unique_lock<std::mutex> lock(mutex_);
  idle_cv_.wait(lock, [this] { return !active_; });
  sim_->ClearFault();
  sim_->Disable();
  return absl::OkStatus();
}

void VirtualAxis::RunUntilIdleLocked(std::unique_lock<std::mutex>& lock) {
  if (!sim_->busy()) return;
  stopping_ = true;
  active_ = true;
  wake_sim_.notify_all();
  // A stop from rest publishes a few samples nobody may read (no motion is
  // running): they must never wait for room.
  ReleaseTelemetryWaits();
  idle_cv_.wait(lock, [this] { return !active_; });
}

void VirtualAxis::CheckHostWatchdogLocked() {
  if (config_.host_watchdog_ms <= 0.0 || stopping_ || stop_pending_.has_value()) return;
  const absl::Duration silent = SinceHostContact();
  if (silent <= absl::Milliseconds(config_.host_watchdog_ms)) return;
  ReportFault({AxisState::kFaulted, kAlertHostWatchdog,
               absl::StrCat("host watchdog: no telemetry read for ",
                            absl::ToInt64Milliseconds(silent), " ms (limit ",
                            config_.host_watchdog_ms, " ms), so the axis ramped to a stop")});
  stop_pending_ = StopKind::kRamp;
  stopping_ = true;
  ReleaseTelemetryWaits();
}

void VirtualAxis::TakeFaultLocked() {
  if (sim_->fault_count() == faults_seen_) return;
  faults_seen_ = sim_->fault_count();
  const SimFault& f = sim_->fault();
  ReportFault({FaultState(f.kind), FaultAlert(f.kind),
               DescribeFault(f, config_.tracking_limit_counts, config_.stage.travel_m)});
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
    // Published without the lock: a full channel may make this wait for the
    // reader (kAccelerated), and commands must not wait behind it.
    lock.unlock();
    ReportSamples(staged_.data(), n);
    ReportCompletedCycles(sim_->completed_cycles());
    lock.lock();
    if (!sim_->busy()) {
      active_ = false;
      stopping_ = false;
      was_active = false;
      if (n == 0) ReportReading(sim_->sample());
      ReportMotionEnded();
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
