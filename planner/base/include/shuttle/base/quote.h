// Request text quoted in an error: cut to a bound, so no request can make
// a status message (and the trailers that carry it) as large as itself.
#pragma once

#include <cstddef>
#include <string>

#include "absl/strings/string_view.h"

namespace shuttle::base {

// [bytes] The most of a value an error message quotes.
inline constexpr size_t kMaxQuotedBytes = 64;

// The longest prefix of `text` of at most `max` bytes that ends on a UTF-8
// character boundary (a proto3 string must stay valid UTF-8).
std::string CutAt(absl::string_view text, size_t max);

// `value` as an error quotes it: a value of more than kMaxQuotedBytes is cut
// there and says its length ("abc... (1048576 bytes)").
std::string Quote(absl::string_view value);

}  // namespace shuttle::base
