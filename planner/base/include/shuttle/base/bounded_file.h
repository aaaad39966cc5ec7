// Reading a small file that someone else names (a config, a motor curve, a
// token, a certificate, a fleet list): a regular file only, and at most a
// stated size, so that /dev/zero, a FIFO or a huge file is an error naming
// the path instead of an exhausted memory or a hung start.
#pragma once

#include <cstddef>
#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

namespace shuttle::base {

// The whole of the regular file at `path` (symlinks followed), at most
// `max_bytes`. `what` leads its errors ("config file" gives "config file
// '/etc/x.yaml' cannot be read: ...").
// NOT_FOUND when it cannot be opened, FAILED_PRECONDITION when it is not a
// regular file, OUT_OF_RANGE when it is larger than `max_bytes`. Never
// blocks on a FIFO or a device.
absl::StatusOr<std::string> ReadBoundedFile(const std::string& path, size_t max_bytes,
                                            absl::string_view what);

}  // namespace shuttle::base
