// The stages a command goes to: --target, --targets a,b,c and --fleet FILE.
#pragma once

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

namespace shuttle::cli {

// Parses a fleet file's text: one host:port per line; '#' starts a comment;
// blank lines are skipped.
std::vector<std::string> ParseFleet(absl::string_view text);

// Reads and parses the fleet file at `path`; fails if it cannot be read or
// names no target.
absl::StatusOr<std::vector<std::string>> ReadFleetFile(const std::string& path);

// Returns the targets of a command: `targets_flag` (comma-separated) and the
// fleet file's, in that order, duplicates dropped; `target` when both are
// empty. `target_given`: --target was typed (it cannot be combined).
absl::StatusOr<std::vector<std::string>> ResolveTargets(const std::string& target,
                                                        bool target_given,
                                                        const std::string& targets_flag,
                                                        const std::string& fleet_path);

}  // namespace shuttle::cli
