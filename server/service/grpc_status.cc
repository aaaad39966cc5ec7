// absl::Status -> grpc::Status with rich error details (rich_status.h).
#include "shuttle/server/service/grpc_status.h"

#include "google/rpc/error_details.pb.h"
#include "shuttle/server/wire/rich_status.h"

namespace shuttle::server {

grpc::Status ToGrpcStatus(const absl::Status& status) {
  if (status.ok()) return grpc::Status::OK;
  const auto code = static_cast<grpc::StatusCode>(status.code());
  const google::rpc::Status rich = RichStatus(status);
  if (rich.details().empty()) return grpc::Status(code, rich.message());
  return grpc::Status(code, rich.message(), rich.SerializeAsString());
}

}  // namespace shuttle::server
