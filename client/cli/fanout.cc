// Thread-per-target fan-out.
#include "cli/fanout.h"

#include <grpcpp/create_channel.h>
#include <grpcpp/security/credentials.h>
#include <grpcpp/support/channel_arguments.h>

#include <algorithm>
#include <atomic>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "cli/exit_codes.h"

namespace shuttle::cli {
namespace {

TargetResult RunOne(const std::string& target, size_t slot, const StubFactory& factory,
                    const TargetCall& call) {
  std::unique_ptr<v1::Motion::StubInterface> stub = factory(target);
  TargetResult result;
  if (stub == nullptr) {
    result.status = grpc::Status(grpc::StatusCode::INTERNAL, "no stub for this target");
    result.exit_code = kExitInternal;
  } else {
    result = call(stub.get(), slot);
  }
  result.target = target;
  return result;
}

}  // namespace

StubFactory InsecureStubFactory() {
  return [](const std::string& target) -> std::unique_ptr<v1::Motion::StubInterface> {
    return v1::Motion::NewStub(grpc::CreateChannel(target, grpc::InsecureChannelCredentials()));
  };
}

StubFactory TlsStubFactory(const TlsOptions& tls) {
  return [tls](const std::string& target) -> std::unique_ptr<v1::Motion::StubInterface> {
    grpc::SslCredentialsOptions ssl;
    ssl.pem_root_certs = tls.root_certs;
    ssl.pem_cert_chain = tls.cert_chain;
    ssl.pem_private_key = tls.private_key;
    grpc::ChannelArguments arguments;
    if (!tls.server_name.empty()) arguments.SetSslTargetNameOverride(tls.server_name);
    return v1::Motion::NewStub(
        grpc::CreateCustomChannel(target, grpc::SslCredentials(ssl), arguments));
  };
}

std::vector<TargetResult> FanOut(const std::vector<std::string>& targets,
                                 const StubFactory& factory, const TargetCall& call) {
  std::vector<TargetResult> results(targets.size());
  if (targets.size() == 1) {
    results[0] = RunOne(targets[0], 0, factory, call);
    return results;
  }
  std::atomic<size_t> next{0};
  std::vector<std::thread> threads;
  const size_t workers = std::min(targets.size(), kMaxFanOutThreads);
  threads.reserve(workers);
  for (size_t w = 0; w < workers; ++w) {
    threads.emplace_back([&] {
      for (size_t i = next.fetch_add(1); i < targets.size(); i = next.fetch_add(1)) {
        results[i] = RunOne(targets[i], i, factory, call);
      }
    });
  }
  for (std::thread& thread : threads) thread.join();
  return results;
}

}  // namespace shuttle::cli
