// Target lists from flags and fleet files.
#include "cli/targets.h"

#include <set>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "absl/strings/strip.h"
#include "shuttle/base/bounded_file.h"

namespace shuttle::cli {
namespace {

// The targets in their order, each once.
class UniqueTargets {
 public:
  void Add(absl::string_view target) {
    std::string name(absl::StripAsciiWhitespace(target));
    if (name.empty() || !seen_.insert(name).second) return;
    list_.push_back(std::move(name));
  }
  std::vector<std::string> Take() { return std::move(list_); }
  size_t size() const { return list_.size(); }

 private:
  std::set<std::string> seen_;
  std::vector<std::string> list_;
};

absl::Status CheckCount(size_t count, absl::string_view where) {
  if (count <= kMaxTargets) return absl::OkStatus();
  return absl::InvalidArgumentError(absl::StrCat(where, ": ", count, " targets, more than the ",
                                                 kMaxTargets, " one command goes to"));
}

}  // namespace

std::vector<std::string> ParseFleet(absl::string_view text) {
  UniqueTargets targets;
  for (absl::string_view line : absl::StrSplit(text, '\n')) {
    const size_t hash = line.find('#');
    if (hash != absl::string_view::npos) line = line.substr(0, hash);
    targets.Add(line);
  }
  return targets.Take();
}

absl::StatusOr<std::vector<std::string>> ReadFleetFile(const std::string& path) {
  absl::StatusOr<std::string> text = base::ReadBoundedFile(path, kMaxFleetFileBytes, "--fleet:");
  if (!text.ok()) return text.status();
  std::vector<std::string> targets = ParseFleet(*text);
  if (targets.empty()) {
    return absl::InvalidArgumentError(absl::StrCat("--fleet: '", path, "' names no target"));
  }
  if (absl::Status s = CheckCount(targets.size(), absl::StrCat("--fleet '", path, "'")); !s.ok()) {
    return s;
  }
  return targets;
}

absl::StatusOr<std::vector<std::string>> ResolveTargets(const std::string& target,
                                                        bool target_given,
                                                        const std::string& targets_flag,
                                                        const std::string& fleet_path) {
  UniqueTargets unique;
  for (absl::string_view name : absl::StrSplit(targets_flag, ',')) unique.Add(name);
  if (!fleet_path.empty()) {
    absl::StatusOr<std::vector<std::string>> fleet = ReadFleetFile(fleet_path);
    if (!fleet.ok()) return fleet.status();
    for (const std::string& name : *fleet) unique.Add(name);
  }
  if (unique.size() > 0) {
    if (target_given) {
      return absl::InvalidArgumentError("--target cannot be combined with --targets or --fleet");
    }
    if (absl::Status s = CheckCount(unique.size(), "--targets and --fleet"); !s.ok()) return s;
    return unique.Take();
  }
  if (!targets_flag.empty()) return absl::InvalidArgumentError("--targets: no target named");
  const std::string single(absl::StripAsciiWhitespace(target));
  if (single.empty()) return absl::InvalidArgumentError("--target: empty");
  return std::vector<std::string>{single};
}

}  // namespace shuttle::cli
