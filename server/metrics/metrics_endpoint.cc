#include "shuttle/server/metrics/metrics_endpoint.h"

#include <exception>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "prometheus/exposer.h"
#include "prometheus/registry.h"
#include "shuttle/server/metrics/live_collector.h"
#include "shuttle/server/metrics/server_metrics.h"

namespace shuttle::server {
namespace {

// Scrapes served at once; a further scraper waits for one of them.
constexpr int kExpositionThreads = 2;

}  // namespace

absl::StatusOr<std::unique_ptr<MetricsEndpoint>> MetricsEndpoint::Start(
    const MetricsConfig& config, ServiceContext& context) {
  std::unique_ptr<MetricsEndpoint> endpoint(new MetricsEndpoint());
  endpoint->live_ = std::make_shared<LiveCollector>(context);
  // civetweb's options: its request_timeout_ms bounds every read and write
  // of a connection, so a scraper that holds one open without reading or
  // sending is dropped; no keep-alive, so an idle one is closed at once.
  std::vector<std::string> options = {
      "listening_ports", config.listen,
      "num_threads", std::to_string(kExpositionThreads),
      "request_timeout_ms", std::to_string(config.timeout_ms),
      "enable_keep_alive", "no"};
  try {
    endpoint->exposer_ = std::make_unique<prometheus::Exposer>(std::move(options));
  } catch (const std::exception& e) {
    return absl::UnavailableError(absl::StrCat(
        "metrics_listen = ", config.listen, ": cannot serve metrics there (", e.what(),
        "): is the port taken or the address not this host's?"));
  }
  endpoint->exposer_->RegisterCollectable(context.metrics->registry());
  endpoint->exposer_->RegisterCollectable(endpoint->live_);
  const std::vector<int> ports = endpoint->exposer_->GetListeningPorts();
  if (ports.empty()) {
    return absl::UnavailableError(
        absl::StrCat("metrics_listen = ", config.listen, ": no port is listening"));
  }
  endpoint->port_ = ports.front();
  return endpoint;
}

MetricsEndpoint::~MetricsEndpoint() = default;

}  // namespace shuttle::server
