// What shuttled counts for Prometheus (README "Metrics"), as the events
// happen: runs, cycles, the running run's figures, RPCs. Figures that are
// a state rather than an event (an axis's state, queue depths, free disk)
// are read at scrape time instead (metrics/live_collector.h).
//
// Every update is a lock-free atomic or a short map lookup: nothing here
// waits for a scrape, and a scrape never holds what a motion needs.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>

#include "shuttle/server/motion/execution_types.h"

namespace prometheus {
class Counter;
class Gauge;
class Histogram;
class Registry;
template <typename T>
class Family;
}  // namespace prometheus

namespace shuttle::server {

// Cycles whose mean period is the measured rate's (shuttle_axis_measured_cycle_hz).
inline constexpr int kMeasuredRateCycles = 10;

// One axis's series. Made by ServerMetrics::ForAxis; lives as long as it.
class AxisMetrics {
 public:
  AxisMetrics(prometheus::Registry& registry, const std::string& axis);

  // A run's record was created on the axis (shuttle_runs_started_total): it
  // is running until RunFinished.
  void RunCreated();
  // Its record was closed with `reason` (shuttle_runs_finished_total).
  void RunFinished(StopReason reason);
  // Its motion started: predicted rate [Hz], the cycles the run asks for and
  // those done before (a resumed run's earlier segments).
  void MotionStarted(double predicted_cycle_hz, int64_t cycles_requested, int64_t cycles_done);
  // The axis's completed-cycle count of the motion now (from its start):
  // the rise since the last call adds to shuttle_axis_cycles_total.
  void MotionCompleted(int64_t completed);
  // A cycle closed: its period [s] (0: closed by the motion's end), its max
  // following error [m] and peak torque [N m].
  void CycleClosed(double period_s, double max_following_error_m, double peak_torque_n_m);
  // The motion ended: the running run's gauges go back to 0.
  void MotionEnded();

 private:
  prometheus::Counter& cycles_total_;
  prometheus::Gauge& measured_cycle_hz_;
  prometheus::Gauge& predicted_cycle_hz_;
  prometheus::Gauge& following_error_m_;
  prometheus::Gauge& peak_torque_n_m_;
  prometheus::Gauge& run_cycles_done_;
  prometheus::Gauge& run_cycles_requested_;
  prometheus::Gauge& runs_running_;
  prometheus::Counter& runs_started_;
  prometheus::Family<prometheus::Counter>& runs_finished_;
  const std::string axis_;
  // The motion thread's own (one motion per axis at a time).
  std::mutex mutex_;
  int64_t motion_completed_ = 0;  // counted of the running motion
  int64_t cycles_before_ = 0;     // a resumed run's earlier cycles
  double periods_s_[kMeasuredRateCycles] = {};  // [s] the last periods, a ring
  int periods_ = 0;                             // written so far
};

class ServerMetrics {
 public:
  ServerMetrics();
  ~ServerMetrics();
  ServerMetrics(const ServerMetrics&) = delete;
  ServerMetrics& operator=(const ServerMetrics&) = delete;

  // The registry the exposition serves.
  const std::shared_ptr<prometheus::Registry>& registry() const { return registry_; }
  // The series of `axis` (a configured axis's name: label values stay bounded).
  AxisMetrics& ForAxis(const std::string& axis);
  // The server listens for gRPC on `grpc_port`: shuttle_server_info's label,
  // so an alert on a metrics target can name the address shuttlectl needs.
  void SetServerInfo(int grpc_port, const std::string& version);
  // An RPC ended with status `code` (its canonical name, "OK",
  // "RESOURCE_EXHAUSTED", ...) after `seconds`; `method` is a known method's
  // full name or "other" (metrics/rpc_metrics.h counts and bounds them).
  void RpcHandled(const std::string& method, const char* code, double seconds);

 private:
  std::shared_ptr<prometheus::Registry> registry_;
  prometheus::Family<prometheus::Counter>& rpc_handled_;
  prometheus::Family<prometheus::Histogram>& rpc_seconds_;
  prometheus::Family<prometheus::Counter>& rpc_refused_;
  prometheus::Family<prometheus::Gauge>& server_info_;
  std::mutex mutex_;
  std::map<std::string, std::unique_ptr<AxisMetrics>> axes_;
};

}  // namespace shuttle::server
