// Target lists from flags and fleet files.
#include "cli/targets.h"

#include <algorithm>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "absl/strings/strip.h"

namespace shuttle::cli {
namespace {

void AddUnique(std::vector<std::string>* targets, absl::string_view target) {
  const std::string name(absl::StripAsciiWhitespace(target));
  if (name.empty()) return;
  if (std::find(targets->begin(), targets->end(), name) == targets->end()) {
    targets->push_back(name);
  }
}

}  // namespace

std::vector<std::string> ParseFleet(absl::string_view text) {
  std::vector<std::string> targets;
  for (absl::string_view line : absl::StrSplit(text, '\n')) {
    const size_t hash = line.find('#');
    if (hash != absl::string_view::npos) line = line.substr(0, hash);
    AddUnique(&targets, line);
  }
  return targets;
}

absl::StatusOr<std::vector<std::string>> ReadFleetFile(const std::string& path) {
  std::ifstream file(path);
  if (!file) return absl::NotFoundError(absl::StrCat("--fleet: cannot read '", path, "'"));
  std::stringstream text;
  text << file.rdbuf();
  std::vector<std::string> targets = ParseFleet(text.str());
  if (targets.empty()) {
    return absl::InvalidArgumentError(absl::StrCat("--fleet: '", path, "' names no target"));
  }
  return targets;
}

absl::StatusOr<std::vector<std::string>> ResolveTargets(const std::string& target,
                                                        bool target_given,
                                                        const std::string& targets_flag,
                                                        const std::string& fleet_path) {
  std::vector<std::string> targets;
  for (absl::string_view name : absl::StrSplit(targets_flag, ',')) AddUnique(&targets, name);
  if (!fleet_path.empty()) {
    absl::StatusOr<std::vector<std::string>> fleet = ReadFleetFile(fleet_path);
    if (!fleet.ok()) return fleet.status();
    for (const std::string& name : *fleet) AddUnique(&targets, name);
  }
  if (!targets.empty()) {
    if (target_given) {
      return absl::InvalidArgumentError("--target cannot be combined with --targets or --fleet");
    }
    return targets;
  }
  if (!targets_flag.empty()) return absl::InvalidArgumentError("--targets: no target named");
  const std::string single(absl::StripAsciiWhitespace(target));
  if (single.empty()) return absl::InvalidArgumentError("--target: empty");
  return std::vector<std::string>{single};
}

}  // namespace shuttle::cli
