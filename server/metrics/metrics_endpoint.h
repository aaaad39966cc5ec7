// The Prometheus exposition: GET /metrics on its own address and its own
// threads (civetweb's, through prometheus-cpp's pull exposer), apart from
// gRPC's. A scrape copies the figures (atomics and short locks) and then
// writes them at the scraper's pace: a slow or hung scraper holds only an
// exposition thread, and is dropped after the timeout.
#pragma once

#include <memory>
#include <string>

#include "absl/status/statusor.h"
#include "shuttle/server/service_context.h"

namespace prometheus {
class Exposer;
}

namespace shuttle::server {

class LiveCollector;

struct MetricsConfig {
  std::string listen;      // HOST:PORT; empty: no exposition (the default)
  int timeout_ms = 10000;  // [ms] a scraper's read or write stalls this long: dropped
};

class MetricsEndpoint {
 public:
  // Serves `context`'s metrics (its ServerMetrics and the live figures) on
  // `config.listen`; UNAVAILABLE naming the address when it cannot be bound.
  static absl::StatusOr<std::unique_ptr<MetricsEndpoint>> Start(const MetricsConfig& config,
                                                                ServiceContext& context);
  ~MetricsEndpoint();  // stops serving before `context` goes
  // The port it listens on (the one picked when listen's port is 0).
  int port() const { return port_; }

 private:
  MetricsEndpoint() = default;
  std::shared_ptr<LiveCollector> live_;
  std::unique_ptr<prometheus::Exposer> exposer_;
  int port_ = 0;
};

}  // namespace shuttle::server
