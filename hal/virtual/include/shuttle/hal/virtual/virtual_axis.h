// The virtual backend of the Axis interface: a physics stage (see
// stage_simulator.h) run on a simulation thread owned by the axis.
//
// Clock: kRealTime paces the simulation to the wall clock in 1 ms chunks of
// simulated time (the default, for a server standing in for hardware);
// kAccelerated runs it as fast as the machine allows (tests, sweeps). The
// thread ticks only while something moves (a sequence, a stop, a coast
// after a fault); an idle axis costs nothing and its clock stands still.
//
// Telemetry: one AxisSample per telemetry period of simulated time (from
// the start of the motion) into the axis's channel (axis.h). kRealTime
// drops the oldest sample of a full channel and counts it
// (AxisStatus::telemetry_dropped); kAccelerated waits for the reader
// (backpressure), so no sample is lost (a stop ends the wait: a reader that
// never reads cannot block a stop). In kAccelerated a motion therefore
// advances only as fast as someone drains its telemetry once the channel
// has filled.
//
// Events it reports to the Axis state machine: faults found by the
// simulated drive (tracking error, travel limit, injected lost link /
// forced tracking shutdown) and the e-stop input; the host watchdog; the
// completed cycles; the end of the motion (the stage at rest). Clear()
// waits for the stage to come to rest. Stop(kRamp | kAbrupt) returns once
// the stage is at rest and in position. The destructor ramps a running
// motion to a stop and joins the thread.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/time/time.h"
#include "shuttle/hal/axis.h"
#include "shuttle/hal/virtual/stage_simulator.h"
#include "shuttle/hal/virtual/virtual_config.h"

namespace shuttle::hal::virtual_stage {

inline constexpr char kVirtualBackendName[] = "virtual";

class VirtualAxis final : public Axis {
 public:
  // Validates `config`, builds the simulation and starts its thread; the
  // axis is kDisabled, the stage at home (position 0) at rest.
  static absl::StatusOr<std::unique_ptr<VirtualAxis>> Create(const VirtualAxisConfig& config);

  ~VirtualAxis() override;

  const VirtualAxisConfig& config() const { return config_; }
  // Returns the simulated time [s] advanced so far, over all motions.
  double simulated_time_s() const;

 private:
  using Clock = std::chrono::steady_clock;

  VirtualAxis(const VirtualAxisConfig& config, std::unique_ptr<StageSimulator> sim);

  AxisDescription DoDescribe() const override;
  absl::Status DoEnable() override;
  absl::Status DoDisable() override;
  absl::Status DoStartMove(const VendorMove& move) override;
  absl::Status DoStop(StopKind kind) override;
  absl::Status DoClear() override;

  // The simulation thread: runs chunks of ticks while active_.
  void Run();
  // Ramps to a stop and faults if the host has been silent past the
  // watchdog. Requires mutex_.
  void CheckHostWatchdogLocked();
  // Reports a new fault of the simulation. Requires mutex_.
  void TakeFaultLocked();
  // Lets the thread run the simulation until it is idle, if it needs to.
  // Requires mutex_ held by `lock`.
  void RunUntilIdleLocked(std::unique_lock<std::mutex>& lock);

  const VirtualAxisConfig config_;
  const std::unique_ptr<StageSimulator> sim_;  // touched by the thread only while active_
  const int ticks_per_chunk_;
  std::vector<AxisSample> staged_;  // the thread's per-chunk samples, allocated once

  mutable std::mutex mutex_;
  std::condition_variable wake_sim_;  // work or a stop
  std::condition_variable idle_cv_;   // the simulation went idle
  // Guarded by mutex_.
  bool active_ = false;    // the thread is (or should be) ticking
  bool stopping_ = false;  // a stop is under way
  bool shutdown_ = false;
  std::optional<StopKind> stop_pending_;
  int64_t faults_seen_ = 0;
  int64_t ticks_run_ = 0;  // over the axis's life

  std::thread thread_;
};

}  // namespace shuttle::hal::virtual_stage
