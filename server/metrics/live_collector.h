// The figures that are a state rather than an event, read when Prometheus
// scrapes: each axis's state and what its state machine has counted
// (faults, e-stops, alerts), stream slots, request queues, the record
// writer's queue, the database's size and the disk's free space. Every read
// is an atomic or a lock held for a copy; none calls a backend, the disk or
// SQLite (the writer's thread refreshes the disk figures every second).
#pragma once

#include <vector>

#include "prometheus/collectable.h"
#include "prometheus/metric_family.h"
#include "shuttle/server/service_context.h"

namespace shuttle::server {

class LiveCollector : public prometheus::Collectable {
 public:
  // `context` outlives the collector (the exposition stops first).
  explicit LiveCollector(ServiceContext& context) : context_(context) {}
  std::vector<prometheus::MetricFamily> Collect() const override;

 private:
  ServiceContext& context_;
};

}  // namespace shuttle::server
