// A field error: the status of a request field that breaks a rule, carrying
// the field's C++ path and its value as a typed payload, so no caller ever
// parses a message to learn which field was wrong.
//
// The path is the field's C++ path from the struct its validator was given,
// e.g. "peak.points[1].speed_rpm" from a MotorModel; a caller that holds that
// struct as a member nests the error under the member's name (InField), and
// the server's conversion layer alone maps the full C++ path to the wire's.
#pragma once

#include <optional>
#include <string>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/string_view.h"

namespace shuttle::base {

struct FieldError {
  std::string path;   // C++ path: "motor.peak.points[1].speed_rpm"
  std::string value;  // the value as printed, "" when the rule is on the whole field
  std::string rule;   // what the value breaks: "must be in [0, 1]"

  // "path = value: rule", or "path: rule" when there is no value; the rule
  // alone when there is no path (an error on the whole of what was checked,
  // which its holder's InField names).
  std::string Message() const;
};

// A status of `code` carrying `error`; its message is error.Message(). A
// value of more than 64 bytes is cut there and says its length (quote.h), so
// a request's string is never quoted whole.
absl::Status FieldStatus(absl::StatusCode code, FieldError error);

// The field error a status carries, if any.
std::optional<FieldError> FieldErrorOf(const absl::Status& status);

// `status` with its field nested under `parent` ("motor" makes "peak" into
// "motor.peak") and its message rebuilt from the payload. A status without
// a field error, or OK, is returned as it is.
absl::Status InField(absl::string_view parent, const absl::Status& status);

// `status` as a whole, as the rule broken at `path`: its message becomes
// "path: <lead><message>", its other payloads stay. For an error that can
// only be pinned on the field holding what failed (e.g. "the planned
// settings: ..." on a plan).
absl::Status OnField(absl::string_view path, const absl::Status& status,
                     absl::string_view lead = "");

// How a value prints in a field error (absl::StrCat's spelling: 6 digits).
template <typename T>
std::string FieldValue(const T& value) {
  return absl::StrCat(value);
}

// INVALID_ARGUMENT: the value is not one the field can take.
template <typename T>
absl::Status InvalidField(absl::string_view path, const T& value, absl::string_view rule) {
  return FieldStatus(absl::StatusCode::kInvalidArgument,
                     {std::string(path), FieldValue(value), std::string(rule)});
}

// INVALID_ARGUMENT on the field as a whole ("motor.peak: needs two points").
absl::Status InvalidField(absl::string_view path, absl::string_view rule);

// OUT_OF_RANGE: a valid value that this stage or motor cannot reach.
template <typename T>
absl::Status FieldOutOfRange(absl::string_view path, const T& value, absl::string_view rule) {
  return FieldStatus(absl::StatusCode::kOutOfRange,
                     {std::string(path), FieldValue(value), std::string(rule)});
}

}  // namespace shuttle::base
