#include "shuttle/server/metrics/rpc_metrics.h"

#include <chrono>
#include <utility>

#include "google/protobuf/descriptor.h"
#include "shuttle/v1/motion.pb.h"
#include "shuttle/wire/status_code_name.h"

namespace shuttle::server {
namespace {

using grpc::experimental::InterceptionHookPoints;

class RpcMetricsInterceptor : public grpc::experimental::Interceptor {
 public:
  RpcMetricsInterceptor(ServerMetrics& metrics, std::string method)
      : metrics_(metrics), method_(std::move(method)), start_(std::chrono::steady_clock::now()) {}
  // A call that ends without a status sent (its client gone) counts as cancelled.
  ~RpcMetricsInterceptor() override {
    if (!counted_) Count(grpc::StatusCode::CANCELLED);
  }

  void Intercept(grpc::experimental::InterceptorBatchMethods* methods) override {
    if (methods->QueryInterceptionHookPoint(InterceptionHookPoints::PRE_SEND_STATUS) &&
        !counted_) {
      Count(methods->GetSendStatus().error_code());
    }
    methods->Proceed();
  }

 private:
  void Count(grpc::StatusCode code) {
    counted_ = true;
    const std::chrono::duration<double> elapsed = std::chrono::steady_clock::now() - start_;
    metrics_.RpcHandled(method_, wire::StatusCodeName(code), elapsed.count());
  }

  ServerMetrics& metrics_;
  const std::string method_;
  const std::chrono::steady_clock::time_point start_;
  bool counted_ = false;
};

class RpcMetricsFactory : public grpc::experimental::ServerInterceptorFactoryInterface {
 public:
  RpcMetricsFactory(std::shared_ptr<ServerMetrics> metrics, std::set<std::string> known)
      : metrics_(std::move(metrics)), known_(std::move(known)) {}

  grpc::experimental::Interceptor* CreateServerInterceptor(
      grpc::experimental::ServerRpcInfo* info) override {
    const char* method = info->method();
    const bool known = method != nullptr && known_.count(method) > 0;
    return new RpcMetricsInterceptor(*metrics_, known ? std::string(method) : "other");
  }

 private:
  const std::shared_ptr<ServerMetrics> metrics_;
  const std::set<std::string> known_;
};

}  // namespace

std::unique_ptr<grpc::experimental::ServerInterceptorFactoryInterface> MakeRpcMetricsInterceptor(
    std::shared_ptr<ServerMetrics> metrics, std::set<std::string> known_methods) {
  return std::make_unique<RpcMetricsFactory>(std::move(metrics), std::move(known_methods));
}

std::set<std::string> ServedMethodNames() {
  std::set<std::string> names;
  // Through a message of motion.proto, so that its descriptor is linked in.
  const google::protobuf::ServiceDescriptor* motion =
      v1::StopRequest::descriptor()->file()->FindServiceByName("Motion");
  for (int i = 0; motion != nullptr && i < motion->method_count(); ++i) {
    names.insert("/" + motion->full_name() + "/" + motion->method(i)->name());
  }
  for (const char* method : {"/grpc.health.v1.Health/Check", "/grpc.health.v1.Health/Watch",
                             "/grpc.reflection.v1alpha.ServerReflection/ServerReflectionInfo"}) {
    names.insert(method);
  }
  return names;
}

}  // namespace shuttle::server
