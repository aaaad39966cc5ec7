// A client process for fault tests: starts one Execute on TARGET with the
// reference settings for CYCLES cycles, prints "accepted RUN_ID" once the
// motion is accepted, then reads the stream until it ends or the process is
// killed (which is the point: it never cancels).
#include <cstdio>
#include <cstdlib>

#include "grpcpp/grpcpp.h"
#include "shuttle/v1/motion.grpc.pb.h"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s TARGET CYCLES\n", argv[0]);
    return 2;
  }
  auto stub = shuttle::v1::Motion::NewStub(
      grpc::CreateChannel(argv[1], grpc::InsecureChannelCredentials()));
  shuttle::v1::ExecuteRequest request;
  request.mutable_vendor_settings()->set_distance_counts(51200);
  request.mutable_vendor_settings()->set_vel_limit_rpm(3000);
  request.mutable_vendor_settings()->set_acc_limit_rpm_s(299880);
  request.mutable_vendor_settings()->set_dwell_ms(1);
  request.set_cycles(std::atoi(argv[2]));
  grpc::ClientContext context;
  auto reader = stub->Execute(&context, request);
  shuttle::v1::ExecuteEvent event;
  while (reader->Read(&event)) {
    if (event.has_accepted()) {
      std::printf("accepted %s\n", event.accepted().run_id().c_str());
      std::fflush(stdout);
    }
  }
  const grpc::Status status = reader->Finish();
  std::printf("finished %d %s\n", status.error_code(), status.error_message().c_str());
  return status.ok() ? 0 : 1;
}
