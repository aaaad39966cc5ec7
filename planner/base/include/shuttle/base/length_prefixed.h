// Strings packed one after another as "<size>:<bytes>", so a part may hold
// any byte: how the core's status payloads (a field error, a rate out of
// reach) carry their fields.
#pragma once

#include <string>

#include "absl/strings/string_view.h"

namespace shuttle::base {

// Appends `part` to `out`.
void AppendLengthPrefixed(std::string& out, absl::string_view part);

// Takes one part off the front of `in`; false when `in` does not start with one.
bool TakeLengthPrefixed(absl::string_view& in, std::string& part);

}  // namespace shuttle::base
