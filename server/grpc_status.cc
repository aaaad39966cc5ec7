// absl::Status -> grpc::Status with rich error details.
#include "grpc_status.h"

#include "absl/strings/match.h"
#include "google/rpc/error_details.pb.h"
#include "wire_paths.h"

namespace shuttle::server {

std::string FieldOf(const absl::Status& status) {
  const std::string message(status.message());
  const size_t eq = message.find(" = ");
  const size_t colon = message.find(": ");
  const size_t end = std::min(eq, colon);
  if (end == std::string::npos || end == 0) return "";
  const std::string field = message.substr(0, end);
  // A field path has no spaces ("motor.peak.points[1].speed_rpm").
  return field.find(' ') == std::string::npos ? field : "";
}

// The longest prefix of `text` of at most `max` bytes that ends on a UTF-8
// character boundary (a proto3 string must stay valid UTF-8).
std::string CutAt(const std::string& text, size_t max) {
  if (text.size() <= max) return text;
  size_t end = max;
  while (end > 0 && (static_cast<unsigned char>(text[end]) & 0xC0) == 0x80) --end;
  return text.substr(0, end);
}

std::string Quote(const std::string& value) {
  constexpr size_t kMaxQuoted = 64;
  if (value.size() <= kMaxQuoted) return value;
  return CutAt(value, kMaxQuoted) + "... (" + std::to_string(value.size()) + " bytes)";
}

absl::Status WithMessage(const absl::Status& status, absl::string_view message) {
  absl::Status out(status.code(), message);
  status.ForEachPayload([&out](absl::string_view type_url, const absl::Cord& payload) {
    out.SetPayload(type_url, payload);
  });
  return out;
}

grpc::Status ToGrpcStatus(const absl::Status& status, const std::string& field_prefix) {
  if (status.ok()) return grpc::Status::OK;
  const auto code = static_cast<grpc::StatusCode>(status.code());
  std::string message(status.message());
  if (message.size() > kMaxStatusMessageBytes) {
    message = CutAt(message, kMaxStatusMessageBytes) + "... (cut)";
  }
  if (status.code() != absl::StatusCode::kInvalidArgument &&
      status.code() != absl::StatusCode::kOutOfRange) {
    return grpc::Status(code, message);
  }
  google::rpc::BadRequest bad_request;
  auto* violation = bad_request.add_field_violations();
  const std::string field = FieldOf(status);
  const bool prefixed = field.empty() || field.compare(0, field_prefix.size(), field_prefix) == 0;
  const std::string wire_field = WireFieldPath(prefixed ? field : field_prefix + field);
  violation->set_field(wire_field);
  // The message leads with the field too: in the wire's spelling there.
  if (!field.empty() && message.compare(0, field.size(), field) == 0) {
    message = (prefixed ? wire_field : WireFieldPath(field)) + message.substr(field.size());
  }
  violation->set_description(message);
  google::rpc::Status rich;
  rich.set_code(static_cast<int>(code));
  rich.set_message(message);
  rich.add_details()->PackFrom(bad_request);
  // Typed details the core attached (e.g. shuttle.v1.RateOutOfReach) go beside it.
  status.ForEachPayload([&rich](absl::string_view type_url, const absl::Cord& payload) {
    if (!absl::StartsWith(type_url, "type.googleapis.com/shuttle.")) return;
    google::protobuf::Any* any = rich.add_details();
    any->set_type_url(std::string(type_url));
    any->set_value(std::string(payload));
  });
  return grpc::Status(code, message, rich.SerializeAsString());
}

}  // namespace shuttle::server
