#include "shuttle/server/metrics/live_collector.h"

#include <deque>
#include <iterator>
#include <string>
#include <utility>

#include "shuttle/hal/axis.h"
#include "shuttle/hal/axis_sample.h"
#include "shuttle/server/motion/execution.h"

namespace shuttle::server {
namespace {

using prometheus::ClientMetric;
using prometheus::MetricFamily;
using prometheus::MetricType;

// The alert bits by their label, in bit order (hal::AxisAlert).
constexpr const char* kAlertLabels[hal::AxisEventCounts::kAlertBits] = {
    "tracking_error", "travel_limit", "link_lost", "e_stop", "torque_saturated", "host_watchdog"};
// The states by their label (the wire's AxisState names, lower case).
constexpr std::pair<hal::AxisState, const char*> kStates[] = {
    {hal::AxisState::kDisabled, "disabled"}, {hal::AxisState::kReady, "ready"},
    {hal::AxisState::kMoving, "moving"},     {hal::AxisState::kFaulted, "faulted"},
    {hal::AxisState::kEStopped, "estopped"}};

class Families {
 public:
  MetricFamily& Add(const char* name, const char* help, MetricType type) {
    families_.push_back(MetricFamily{name, help, type, {}});
    return families_.back();  // a deque's references stay valid as it grows
  }
  std::vector<MetricFamily> Take() {
    return std::vector<MetricFamily>(std::make_move_iterator(families_.begin()),
                                     std::make_move_iterator(families_.end()));
  }

 private:
  std::deque<MetricFamily> families_;
};

void Sample(MetricFamily& family, std::vector<ClientMetric::Label> labels, double value) {
  ClientMetric metric;
  metric.label = std::move(labels);
  if (family.type == MetricType::Counter) {
    metric.counter.value = value;
  } else {
    metric.gauge.value = value;
  }
  family.metric.push_back(std::move(metric));
}

}  // namespace

std::vector<MetricFamily> LiveCollector::Collect() const {
  Families out;
  MetricFamily& state = out.Add("shuttle_axis_state",
                                "1 for the axis's state, 0 for the others (one series per state)",
                                MetricType::Gauge);
  MetricFamily& alerts = out.Add("shuttle_axis_alerts_total",
                                 "Times each alert rose on the axis (latched or live)",
                                 MetricType::Counter);
  MetricFamily& faults =
      out.Add("shuttle_axis_faults_total", "Times the axis entered faulted", MetricType::Counter);
  MetricFamily& estops =
      out.Add("shuttle_axis_estops_total", "Times the axis entered e-stopped", MetricType::Counter);
  MetricFamily& watchdog =
      out.Add("shuttle_axis_host_watchdog_trips_total",
              "Times the axis ramped to a stop because the host fell silent", MetricType::Counter);
  MetricFamily& busy = out.Add("shuttle_axis_busy", "1 while a motion holds the axis",
                               MetricType::Gauge);
  MetricFamily& free_time = out.Add(
      "shuttle_record_free_recording_seconds",
      "Free disk as recording time on the axis [s] (/3600: DescribeStage's record_free_hours; "
      "the default record policy, 2 Hz cycles at the axis's telemetry rate)",
      MetricType::Gauge);
  const uint64_t free_bytes = context_.runs != nullptr ? context_.runs->LastFreeBytes() : 0;
  for (const AxisEntry* entry : context_.axes.All()) {
    const hal::AxisState now = entry->axis->state();
    for (const auto& [s, label] : kStates) {
      Sample(state, {{"axis", entry->name}, {"state", label}}, s == now ? 1 : 0);
    }
    const hal::AxisEventCounts counts = entry->axis->event_counts();
    for (int bit = 0; bit < hal::AxisEventCounts::kAlertBits; ++bit) {
      Sample(alerts, {{"axis", entry->name}, {"alert", kAlertLabels[bit]}},
             static_cast<double>(counts.alert_rises[bit]));
    }
    Sample(faults, {{"axis", entry->name}}, static_cast<double>(counts.faults));
    Sample(estops, {{"axis", entry->name}}, static_cast<double>(counts.estops));
    Sample(watchdog, {{"axis", entry->name}},
           static_cast<double>(counts.alert_rises[5]));  // kAlertHostWatchdog = 1 << 5
    Sample(busy, {{"axis", entry->name}}, entry->owned.load() ? 1 : 0);
    Sample(free_time, {{"axis", entry->name}},
           3600.0 * FreeRecordingHours(free_bytes, entry->default_telemetry_hz));
  }
  static_assert(hal::kAlertHostWatchdog == 1u << 5, "the watchdog's bit is counted by index");

  if (context_.streams != nullptr) {
    Sample(out.Add("shuttle_streams_in_use", "Streaming calls (Execute, Sweep, WatchRun) holding "
                   "a slot", MetricType::Gauge),
           {}, context_.streams->used());
    Sample(out.Add("shuttle_streams_max", "Stream slots (limits.max_streams)", MetricType::Gauge),
           {}, context_.streams->max());
  }
  MetricFamily& queued = out.Add("shuttle_request_queue_depth",
                                 "Requests waiting for a thread, by pool", MetricType::Gauge);
  MetricFamily& capacity = out.Add("shuttle_request_queue_capacity",
                                   "Requests a pool lets wait (past it RESOURCE_EXHAUSTED)",
                                   MetricType::Gauge);
  for (const auto& [pool, name] :
       {std::pair{context_.requests.get(), "requests"},
        std::pair{context_.record_requests.get(), "records"},
        std::pair{context_.identify_requests.get(), "identify"}}) {
    if (pool == nullptr) continue;
    Sample(queued, {{"pool", name}}, static_cast<double>(pool->queued()));
    Sample(capacity, {{"pool", name}}, static_cast<double>(pool->max_queued()));
  }
  if (context_.records != nullptr) {
    Sample(out.Add("shuttle_record_queue_batches",
                   "Telemetry batches (about 20 ms each) queued for the disk or being written",
                   MetricType::Gauge),
           {}, static_cast<double>(context_.records->queued_batches()));
    Sample(out.Add("shuttle_record_write_errors_total",
                   "Run-record writes that failed (telemetry parts, closes)", MetricType::Counter),
           {}, static_cast<double>(context_.records->write_errors()));
  }
  if (context_.runs != nullptr) {
    Sample(out.Add("shuttle_record_written_bytes_total",
                   "Bytes of database pages written (SQLite page writes, WAL included)",
                   MetricType::Counter),
           {}, static_cast<double>(context_.runs->WrittenBytes()));
    Sample(out.Add("shuttle_record_database_bytes", "The run database's file and its WAL",
                   MetricType::Gauge),
           {}, static_cast<double>(context_.runs->LastFileBytes()));
    Sample(out.Add("shuttle_record_free_bytes",
                   "Free disk where the run database is (to an unprivileged writer)",
                   MetricType::Gauge),
           {}, static_cast<double>(free_bytes));
  }
  return out.Take();
}

}  // namespace shuttle::server
