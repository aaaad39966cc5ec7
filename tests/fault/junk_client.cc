// An attacker process for fault tests: CALLERS threads, each on its own
// connection, send junk Plan requests (valid protobuf: 1,000,000 empty
// curve points, 2 MB) to TARGET without pause until the process gets
// SIGTERM, then print "calls N". With CA_FILE the connections are TLS
// (and carry no token: every call is UNAUTHENTICATED).
#include <signal.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <future>
#include <sstream>
#include <thread>
#include <vector>

#include "grpcpp/generic/generic_stub.h"
#include "grpcpp/grpcpp.h"
#include "shuttle/v1/plan.pb.h"

namespace {

std::atomic<bool> stopping{false};

void OnTerm(int) { stopping.store(true); }

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3 && argc != 4) {
    std::fprintf(stderr, "usage: %s TARGET CALLERS [CA_FILE]\n", argv[0]);
    return 2;
  }
  signal(SIGTERM, OnTerm);
  const std::string target = argv[1];
  const int callers = std::atoi(argv[2]);
  std::shared_ptr<grpc::ChannelCredentials> credentials = grpc::InsecureChannelCredentials();
  if (argc == 4) {
    std::ifstream in(argv[3]);
    std::stringstream pem;
    pem << in.rdbuf();
    grpc::SslCredentialsOptions options;
    options.pem_root_certs = pem.str();
    credentials = grpc::SslCredentials(options);
  }
  shuttle::v1::PlanRequest junk;
  for (int i = 0; i < 1000000; ++i) junk.mutable_stage()->mutable_motor()->add_peak();
  junk.mutable_max_rate()->set_stroke_m(0.04);
  const std::string bytes = junk.SerializeAsString();
  std::atomic<long> calls{0};
  std::vector<std::thread> threads;
  for (int c = 0; c < callers; ++c) {
    threads.emplace_back([&, c] {
      grpc::ChannelArguments args;
      args.SetInt("shuttle.junk.caller", c);  // one connection each
      grpc::GenericStub stub(grpc::CreateCustomChannel(target, credentials, args));
      while (!stopping.load()) {
        grpc::ClientContext ctx;
        ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(20));
        grpc::Slice slice(bytes);
        const grpc::ByteBuffer request(&slice, 1);
        grpc::ByteBuffer response;
        std::promise<void> done;
        stub.UnaryCall(&ctx, "/shuttle.v1.Motion/Plan", grpc::StubOptions(), &request, &response,
                       [&done](grpc::Status) { done.set_value(); });
        done.get_future().wait();
        ++calls;
      }
    });
  }
  std::printf("started %d\n", callers);
  std::fflush(stdout);
  for (std::thread& t : threads) t.join();
  std::printf("calls %ld\n", calls.load());
  return 0;
}
