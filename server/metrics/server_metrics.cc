#include "shuttle/server/metrics/server_metrics.h"

#include <algorithm>
#include <chrono>
#include <string_view>

#include "prometheus/counter.h"
#include "prometheus/family.h"
#include "prometheus/gauge.h"
#include "prometheus/histogram.h"
#include "prometheus/registry.h"

namespace shuttle::server {
namespace {

prometheus::Counter& AxisCounter(prometheus::Registry& registry, const std::string& axis,
                                 const char* name, const char* help) {
  return prometheus::BuildCounter().Name(name).Help(help).Register(registry).Add({{"axis", axis}});
}

prometheus::Gauge& AxisGauge(prometheus::Registry& registry, const std::string& axis,
                             const char* name, const char* help) {
  return prometheus::BuildGauge().Name(name).Help(help).Register(registry).Add({{"axis", axis}});
}

// [s] From a Plan (tens of microseconds) to a week-long Execute stream.
const prometheus::Histogram::BucketBoundaries& RpcBuckets() {
  static const auto* const buckets = new prometheus::Histogram::BucketBoundaries{
      0.0001, 0.00025, 0.0005, 0.001, 0.0025, 0.005, 0.01, 0.025, 0.05, 0.1, 0.25,
      0.5,    1,       2.5,    5,     10,     60,    600,   3600,  86400};
  return *buckets;
}

}  // namespace

AxisMetrics::AxisMetrics(prometheus::Registry& registry, const std::string& axis)
    : cycles_total_(AxisCounter(registry, axis, "shuttle_axis_cycles_total",
                                "Cycles the axis completed, over every run")),
      measured_cycle_hz_(AxisGauge(
          registry, axis, "shuttle_axis_measured_cycle_hz",
          "The running run's measured cycle rate [Hz]: the mean period of its last 10 cycles; "
          "0 while no run moves")),
      predicted_cycle_hz_(AxisGauge(registry, axis, "shuttle_axis_predicted_cycle_hz",
                                    "The running run's predicted cycle rate [Hz]; 0 while no "
                                    "run moves")),
      following_error_m_(AxisGauge(registry, axis, "shuttle_axis_following_error_max_meters",
                                   "The last closed cycle's largest |commanded - measured| "
                                   "position [m]")),
      peak_torque_n_m_(AxisGauge(registry, axis, "shuttle_axis_peak_torque_newton_meters",
                                 "The last closed cycle's largest |torque| [N m]")),
      run_cycles_done_(AxisGauge(registry, axis, "shuttle_run_cycles_done",
                                 "The running run's cycles done, earlier segments included; 0 "
                                 "while none runs")),
      run_cycles_requested_(AxisGauge(registry, axis, "shuttle_run_cycles_requested",
                                      "The running run's cycles asked for; 0 while none runs")),
      runs_running_(AxisGauge(registry, axis, "shuttle_runs_running",
                              "Runs on the axis whose record is open (0 or 1)")),
      runs_started_(AxisCounter(registry, axis, "shuttle_runs_started_total",
                                "Runs whose record was created on the axis (a resume counts "
                                "again)")),
      runs_finished_(prometheus::BuildCounter()
                         .Name("shuttle_runs_finished_total")
                         .Help("Runs whose record was closed, by stop reason")
                         .Register(registry)),
      axis_(axis) {
  // Every reason's series from the start, at 0: increase() sees the first
  // run that ends with it (a series born at 1 shows no increase).
  for (StopReason reason :
       {StopReason::kCompleted, StopReason::kCancelled, StopReason::kDeadline,
        StopReason::kStopped, StopReason::kFault, StopReason::kEStop, StopReason::kShutdown,
        StopReason::kStorage, StopReason::kError, StopReason::kLimit}) {
    runs_finished_.Add({{"axis", axis_}, {"reason", StopReasonLabel(reason)}});
  }
}

void AxisMetrics::RunCreated() {
  runs_started_.Increment();
  runs_running_.Set(1);
}

void AxisMetrics::RunFinished(StopReason reason) {
  runs_finished_.Add({{"axis", axis_}, {"reason", StopReasonLabel(reason)}}).Increment();
  runs_running_.Set(0);
}

void AxisMetrics::MotionStarted(double predicted_cycle_hz, int64_t cycles_requested,
                                int64_t cycles_done) {
  std::lock_guard<std::mutex> lock(mutex_);
  motion_completed_ = 0;
  cycles_before_ = cycles_done;
  periods_ = 0;
  predicted_cycle_hz_.Set(predicted_cycle_hz);
  measured_cycle_hz_.Set(0);
  run_cycles_requested_.Set(static_cast<double>(cycles_requested));
  run_cycles_done_.Set(static_cast<double>(cycles_done));
}

void AxisMetrics::MotionCompleted(int64_t completed) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (completed <= motion_completed_) return;  // a counter never goes down
  cycles_total_.Increment(static_cast<double>(completed - motion_completed_));
  motion_completed_ = completed;
  run_cycles_done_.Set(static_cast<double>(cycles_before_ + completed));
}

void AxisMetrics::CycleClosed(double period_s, double max_following_error_m,
                              double peak_torque_n_m) {
  following_error_m_.Set(max_following_error_m);
  peak_torque_n_m_.Set(peak_torque_n_m);
  if (period_s <= 0) return;  // closed by the motion's end: no period
  std::lock_guard<std::mutex> lock(mutex_);
  periods_s_[periods_ % kMeasuredRateCycles] = period_s;
  ++periods_;
  const int n = std::min(periods_, kMeasuredRateCycles);
  double sum_s = 0.0;
  for (int i = 0; i < n; ++i) sum_s += periods_s_[i];
  measured_cycle_hz_.Set(n / sum_s);
}

void AxisMetrics::MotionEnded() {
  std::lock_guard<std::mutex> lock(mutex_);
  measured_cycle_hz_.Set(0);
  predicted_cycle_hz_.Set(0);
  run_cycles_done_.Set(0);
  run_cycles_requested_.Set(0);
}

ServerMetrics::ServerMetrics()
    : registry_(std::make_shared<prometheus::Registry>()),
      rpc_handled_(prometheus::BuildCounter()
                       .Name("shuttle_rpc_handled_total")
                       .Help("RPCs ended, by method and status code")
                       .Register(*registry_)),
      rpc_seconds_(prometheus::BuildHistogram()
                       .Name("shuttle_rpc_handling_seconds")
                       .Help("RPC time from arrival to status [s], by method (a stream's whole "
                             "life)")
                       .Register(*registry_)),
      rpc_refused_(prometheus::BuildCounter()
                       .Name("shuttle_rpc_refused_total")
                       .Help("RPCs refused with RESOURCE_EXHAUSTED (full stream slots or "
                             "request queue), by method")
                       .Register(*registry_)),
      server_info_(prometheus::BuildGauge()
                       .Name("shuttle_server_info")
                       .Help("1, labelled with the server's gRPC port and version")
                       .Register(*registry_)) {
  prometheus::BuildGauge()
      .Name("shuttle_server_start_time_seconds")
      .Help("When the server started [s since the Unix epoch]")
      .Register(*registry_)
      .Add({})
      .Set(std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch())
               .count());
}

void ServerMetrics::SetServerInfo(int grpc_port, const std::string& version) {
  server_info_.Add({{"grpc_port", std::to_string(grpc_port)}, {"version", version}}).Set(1);
}

ServerMetrics::~ServerMetrics() = default;

AxisMetrics& ServerMetrics::ForAxis(const std::string& axis) {
  std::lock_guard<std::mutex> lock(mutex_);
  std::unique_ptr<AxisMetrics>& entry = axes_[axis];
  if (entry == nullptr) entry = std::make_unique<AxisMetrics>(*registry_, axis);
  return *entry;
}

void ServerMetrics::RpcHandled(const std::string& method, const char* code, double seconds) {
  rpc_handled_.Add({{"method", method}, {"code", code}}).Increment();
  rpc_seconds_.Add({{"method", method}}, RpcBuckets()).Observe(seconds);
  if (std::string_view(code) == "RESOURCE_EXHAUSTED") {
    rpc_refused_.Add({{"method", method}}).Increment();
  }
}

}  // namespace shuttle::server
