// The field error's payload: three length-prefixed strings, so a path or a
// value may hold any byte.
#include "shuttle/base/field_error.h"

#include <utility>

#include "absl/strings/cord.h"
#include "absl/strings/numbers.h"
#include "shuttle/base/length_prefixed.h"
#include "shuttle/base/quote.h"

namespace shuttle::base {
namespace {

constexpr absl::string_view kPayloadUrl = "shuttle.base.FieldError";

}  // namespace

void AppendLengthPrefixed(std::string& out, absl::string_view part) {
  absl::StrAppend(&out, part.size(), ":", part);
}

bool TakeLengthPrefixed(absl::string_view& in, std::string& part) {
  const size_t colon = in.find(':');
  size_t size = 0;
  if (colon == absl::string_view::npos || !absl::SimpleAtoi(in.substr(0, colon), &size) ||
      size > in.size() - colon - 1) {
    return false;
  }
  part = std::string(in.substr(colon + 1, size));
  in.remove_prefix(colon + 1 + size);
  return true;
}

std::string FieldError::Message() const {
  if (path.empty()) return value.empty() ? rule : absl::StrCat(value, ": ", rule);
  return value.empty() ? absl::StrCat(path, ": ", rule)
                       : absl::StrCat(path, " = ", value, ": ", rule);
}

namespace {

// The status of `error` as it is (its value already quoted).
absl::Status StatusOf(absl::StatusCode code, const FieldError& error) {
  absl::Status status(code, error.Message());
  std::string payload;
  AppendLengthPrefixed(payload, error.path);
  AppendLengthPrefixed(payload, error.value);
  AppendLengthPrefixed(payload, error.rule);
  status.SetPayload(kPayloadUrl, absl::Cord(std::move(payload)));
  return status;
}

}  // namespace

absl::Status FieldStatus(absl::StatusCode code, FieldError error) {
  error.value = Quote(error.value);
  return StatusOf(code, error);
}

std::optional<FieldError> FieldErrorOf(const absl::Status& status) {
  const auto payload = status.GetPayload(kPayloadUrl);  // absl::optional<absl::Cord>
  if (!payload) return std::nullopt;
  const std::string flat(*payload);
  absl::string_view in = flat;
  FieldError error;
  if (!TakeLengthPrefixed(in, error.path) || !TakeLengthPrefixed(in, error.value) ||
      !TakeLengthPrefixed(in, error.rule) || !in.empty()) {
    return std::nullopt;
  }
  return error;
}

absl::Status InField(absl::string_view parent, const absl::Status& status) {
  std::optional<FieldError> error = FieldErrorOf(status);
  if (!error) return status;
  error->path = error->path.empty() ? std::string(parent) : absl::StrCat(parent, ".", error->path);
  absl::Status nested = StatusOf(status.code(), *error);
  status.ForEachPayload([&nested](absl::string_view url, const absl::Cord& payload) {
    if (url != kPayloadUrl) nested.SetPayload(url, payload);
  });
  return nested;
}

absl::Status OnField(absl::string_view path, const absl::Status& status, absl::string_view lead) {
  if (status.ok()) return status;
  absl::Status pinned = StatusOf(
      status.code(), {std::string(path), std::string(), absl::StrCat(lead, status.message())});
  status.ForEachPayload([&pinned](absl::string_view url, const absl::Cord& payload) {
    if (url != kPayloadUrl) pinned.SetPayload(url, payload);
  });
  return pinned;
}

absl::Status InvalidField(absl::string_view path, absl::string_view rule) {
  return FieldStatus(absl::StatusCode::kInvalidArgument,
                     {std::string(path), std::string(), std::string(rule)});
}

}  // namespace shuttle::base
