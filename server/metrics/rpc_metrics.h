// Counts every RPC the server answers, by method and status code, with its
// time from arrival to status: a gRPC server interceptor, so no handler
// counts anything itself.
#pragma once

#include <memory>
#include <set>
#include <string>

#include "grpcpp/support/server_interceptor.h"
#include "shuttle/server/metrics/server_metrics.h"

namespace shuttle::server {

// Methods outside `known_methods` (full names, "/shuttle.v1.Motion/Plan")
// are counted as "other": a client cannot grow the label set.
std::unique_ptr<grpc::experimental::ServerInterceptorFactoryInterface> MakeRpcMetricsInterceptor(
    std::shared_ptr<ServerMetrics> metrics, std::set<std::string> known_methods);

// The full names of every method of the services shuttled serves:
// shuttle.v1.Motion, grpc.health.v1.Health, server reflection.
std::set<std::string> ServedMethodNames();

}  // namespace shuttle::server
