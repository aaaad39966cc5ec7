// One call on several stages at once: a bounded pool of threads (at most
// kMaxFanOutThreads), each target with its own channel and stub; results in
// the order of the targets.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "cli/target_result.h"
#include "shuttle/v1/motion.grpc.pb.h"

namespace shuttle::cli {

// Makes the stub for a target ("host:port").
using StubFactory =
    std::function<std::unique_ptr<v1::Motion::StubInterface>(const std::string& target)>;

// Returns a factory of real stubs over insecure channels (the server listens
// on 127.0.0.1 by default).
StubFactory InsecureStubFactory();

// TLS for the channel: PEM contents (not paths); empty root_certs: the
// system's roots.
struct TlsOptions {
  std::string root_certs;  // CA bundle that signed the server's certificate
  std::string cert_chain;  // client certificate (mTLS), with private_key
  std::string private_key;
  std::string server_name;  // overrides the name checked in the server's certificate
};

// Returns a factory of stubs over TLS channels.
StubFactory TlsStubFactory(const TlsOptions& tls);

// Runs the command of one target, `slot` being its index in the target list.
using TargetCall = std::function<TargetResult(v1::Motion::StubInterface* stub, size_t slot)>;

// The most targets called at once; past it a target waits for a thread.
inline constexpr size_t kMaxFanOutThreads = 64;

// Runs `call` for every target, at most kMaxFanOutThreads at once (in the
// calling thread when there is one target), and returns one result per
// target, `target` filled in.
std::vector<TargetResult> FanOut(const std::vector<std::string>& targets,
                                 const StubFactory& factory, const TargetCall& call);

}  // namespace shuttle::cli
