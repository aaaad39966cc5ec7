// Decoding of google.rpc.Status details carried by a grpc::Status.
#include "cli/rpc_error.h"

#include <string>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "google/rpc/error_details.pb.h"

namespace shuttle::cli {

const char* StatusCodeName(grpc::StatusCode code) {
  switch (code) {
    case grpc::StatusCode::OK:
      return "OK";
    case grpc::StatusCode::CANCELLED:
      return "CANCELLED";
    case grpc::StatusCode::UNKNOWN:
      return "UNKNOWN";
    case grpc::StatusCode::INVALID_ARGUMENT:
      return "INVALID_ARGUMENT";
    case grpc::StatusCode::DEADLINE_EXCEEDED:
      return "DEADLINE_EXCEEDED";
    case grpc::StatusCode::NOT_FOUND:
      return "NOT_FOUND";
    case grpc::StatusCode::ALREADY_EXISTS:
      return "ALREADY_EXISTS";
    case grpc::StatusCode::PERMISSION_DENIED:
      return "PERMISSION_DENIED";
    case grpc::StatusCode::RESOURCE_EXHAUSTED:
      return "RESOURCE_EXHAUSTED";
    case grpc::StatusCode::FAILED_PRECONDITION:
      return "FAILED_PRECONDITION";
    case grpc::StatusCode::ABORTED:
      return "ABORTED";
    case grpc::StatusCode::OUT_OF_RANGE:
      return "OUT_OF_RANGE";
    case grpc::StatusCode::UNIMPLEMENTED:
      return "UNIMPLEMENTED";
    case grpc::StatusCode::INTERNAL:
      return "INTERNAL";
    case grpc::StatusCode::UNAVAILABLE:
      return "UNAVAILABLE";
    case grpc::StatusCode::DATA_LOSS:
      return "DATA_LOSS";
    case grpc::StatusCode::UNAUTHENTICATED:
      return "UNAUTHENTICATED";
    default:
      return "UNKNOWN_CODE";
  }
}

RpcError DecodeRpcError(const grpc::Status& status) {
  RpcError error;
  error.code = status.error_code();
  error.message = status.error_message();
  if (status.error_details().empty()) return error;
  google::rpc::Status details;
  if (!details.ParseFromString(status.error_details())) return error;
  if (error.message.empty()) error.message = details.message();
  for (const google::protobuf::Any& any : details.details()) {
    if (v1::RateOutOfReach reach; any.Is<v1::RateOutOfReach>() && any.UnpackTo(&reach)) {
      error.out_of_reach = reach;
      continue;
    }
    google::rpc::BadRequest bad_request;
    if (!any.Is<google::rpc::BadRequest>() || !any.UnpackTo(&bad_request)) continue;
    for (const auto& violation : bad_request.field_violations()) {
      error.violations.push_back({violation.field(), violation.description()});
    }
  }
  return error;
}

std::string FormatRpcError(const RpcError& error, const std::string& prefix) {
  std::string text = absl::StrCat(prefix, StatusCodeName(error.code), ": ", error.message);
  for (const FieldViolation& violation : error.violations) {
    if (violation.description == error.message) {
      absl::StrAppend(&text, "\n  field ", violation.field);
    } else {
      absl::StrAppend(&text, "\n  field ", violation.field, ": ", violation.description);
    }
  }
  if (error.out_of_reach) {
    const v1::RateOutOfReach& r = *error.out_of_reach;
    absl::StrAppend(&text, absl::StrFormat("\n  max rate at %.4g m: %.4g Hz", r.stroke_m(),
                                           r.max_cycle_hz_at_stroke()));
    if (r.max_stroke_m_at_rate() > 0.0) {
      absl::StrAppend(&text,
                      absl::StrFormat("\n  max stroke at %.4g Hz: %.4g m\n  (or "
                                      "--allow-shorter-stroke to keep %.4g Hz on a shorter stroke)",
                                      r.requested_cycle_hz(), r.max_stroke_m_at_rate(),
                                      r.requested_cycle_hz()));
    } else {
      absl::StrAppend(&text,
                      absl::StrFormat("\n  no stroke reaches %.4g Hz", r.requested_cycle_hz()));
    }
  }
  return text;
}

}  // namespace shuttle::cli
