// One shuttlectl command (a verb): its subcommand and flags, the request it
// builds, and the call it makes on each target with the output of that
// call. One file per verb under cli/verbs/, listed in verbs/verbs.cc; the
// app (cli/app.cc) parses, fans out over the targets and reports.
#pragma once

#include <CLI/CLI.hpp>

#include <cstddef>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "cli/calls.h"
#include "cli/fanout.h"
#include "cli/flags.h"
#include "cli/progress.h"
#include "cli/target_result.h"

namespace shuttle::cli {

struct AppEnvironment;

// What the app gives a verb once the command line is parsed.
struct VerbContext {
  const GlobalFlags& global;
  const CallOptions& options;
  OutputFormat format;
  Progress& progress;
  const std::vector<std::string>& targets;
  const AppEnvironment& env;
  // The target's output: format, progress slot and label.
  TargetOutput Output(size_t slot, const std::string& label) const {
    return TargetOutput{format, &progress, slot, label};
  }
};

class Verb {
 public:
  virtual ~Verb() = default;
  // Adds its subcommand (and its flags) to `app`.
  virtual void Define(CLI::App& app) = 0;
  // Whether the command line chose it.
  virtual bool Chosen() const = 0;
  // A stream (no default deadline, a progress bar of ProgressUnit).
  virtual bool Streaming() const { return false; }
  virtual const char* ProgressUnit() const { return "points"; }
  // Writes its rows to stdout as they come with `targets` targets (no
  // progress bar on a terminal then).
  virtual bool StreamsRows(size_t /*targets*/) const { return false; }
  // A verb that brings its own targets (fleet run): them, or a usage error;
  // nullopt: the global flags' targets.
  virtual std::optional<absl::StatusOr<std::vector<std::string>>> OwnTargets(
      const CLI::App& /*app*/, const GlobalFlags& /*global*/) {
    return std::nullopt;
  }
  // The prefix of a target's info lines.
  virtual std::string Label(size_t slot, const std::vector<std::string>& targets) const {
    return targets.size() > 1 ? targets[slot] + ": " : std::string();
  }
  // The call of each target, or a usage error (nothing is sent then).
  virtual absl::StatusOr<TargetCall> Prepare(const VerbContext& context) = 0;
  // Renames the results' targets before they are written (fleet stages).
  virtual void Relabel(std::vector<TargetResult>& /*results*/) const {}
};

}  // namespace shuttle::cli
