// The stages a command goes to: --target, --targets a,b,c and --fleet FILE.
#pragma once

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

namespace shuttle::cli {

// The most stages one command goes to, and the largest fleet file read.
inline constexpr size_t kMaxTargets = 4096;
inline constexpr size_t kMaxFleetFileBytes = 1 << 20;  // [bytes]

// Parses a fleet file's text: one host:port per line; '#' starts a comment;
// blank lines are skipped, duplicates dropped.
std::vector<std::string> ParseFleet(absl::string_view text);

// Reads and parses the fleet file at `path` (a regular file of at most
// kMaxFleetFileBytes); fails if it cannot be read, names no target or more
// than kMaxTargets.
absl::StatusOr<std::vector<std::string>> ReadFleetFile(const std::string& path);

// Returns the targets of a command: `targets_flag` (comma-separated) and the
// fleet file's, in that order, duplicates dropped; `target` when both are
// empty. `target_given`: --target was typed (it cannot be combined). At
// most kMaxTargets.
absl::StatusOr<std::vector<std::string>> ResolveTargets(const std::string& target,
                                                        bool target_given,
                                                        const std::string& targets_flag,
                                                        const std::string& fleet_path);

}  // namespace shuttle::cli
