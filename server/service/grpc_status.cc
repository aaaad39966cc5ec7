// absl::Status -> grpc::Status with rich error details.
#include "shuttle/server/service/grpc_status.h"

#include <optional>

#include "absl/strings/match.h"
#include "google/rpc/error_details.pb.h"
#include "shuttle/base/field_error.h"
#include "shuttle/base/quote.h"
#include "shuttle/server/wire/plan_wire.h"
#include "shuttle/server/wire/wire_paths.h"

namespace shuttle::server {

// The message sent: the field error's, in the wire's spelling, or the
// status's own; cut past kMaxStatusMessageBytes.
std::string WireMessage(const absl::Status& status, const std::optional<base::FieldError>& field) {
  std::string message = field ? field->Message() : std::string(status.message());
  if (message.size() > kMaxStatusMessageBytes) {
    message = base::CutAt(message, kMaxStatusMessageBytes) + "... (cut)";
  }
  return message;
}

grpc::Status ToGrpcStatus(const absl::Status& status) {
  if (status.ok()) return grpc::Status::OK;
  const auto code = static_cast<grpc::StatusCode>(status.code());
  std::optional<base::FieldError> field = base::FieldErrorOf(status);
  if (field) field->path = WireFieldPath(field->path);
  const std::string message = WireMessage(status, field);
  if (status.code() != absl::StatusCode::kInvalidArgument &&
      status.code() != absl::StatusCode::kOutOfRange) {
    return grpc::Status(code, message);
  }
  google::rpc::BadRequest bad_request;
  auto* violation = bad_request.add_field_violations();
  violation->set_field(field ? field->path : "");
  violation->set_description(message);
  google::rpc::Status rich;
  rich.set_code(static_cast<int>(code));
  rich.set_message(message);
  rich.add_details()->PackFrom(bad_request);
  // A refusal the core made with what is reachable goes beside it.
  AddRateOutOfReachDetail(status, rich);
  return grpc::Status(code, message, rich.SerializeAsString());
}

}  // namespace shuttle::server
