// shuttlectl fleet run FILE: every stage of a fleet file executes its own
// request, at once; one table, one exit code. shuttlectl fleet status FILE:
// each stage's newest run on its axis, one table of their progress.
#include "absl/strings/str_cat.h"
#include "cli/app.h"
#include "cli/fleet_file.h"
#include "cli/verbs/verbs.h"

namespace shuttle::cli {
namespace {

class FleetRunVerb final : public Verb {
 public:
  void Define(CLI::App& app) override {
    CLI::App* fleet = app.add_subcommand(
        "fleet", "several stages at once, each with its own request (see `fleet run`)");
    fleet->require_subcommand(1);
    command_ = fleet->add_subcommand(
        "run",
        "execute every stage of a fleet file concurrently, each its own request (YAML: stages: "
        "target, axis, stroke, rate, cycles, load, dwell, duty, allow_shorter_stroke); progress "
        "per stage, one table, one exit code; a failing stage never stops the others");
    command_->add_option("FILE", file_, "the fleet file (client/cli/README.md)")->required();
    status_ = fleet->add_subcommand(
        "status", "each stage's newest run on its axis: one table of their state and progress "
                  "(cycles done and requested, rates, time left)");
    status_->add_option("FILE", file_, "the fleet file (client/cli/README.md)")->required();
  }
  bool Chosen() const override { return command_->parsed() || status_->parsed(); }
  bool Streaming() const override { return command_->parsed(); }
  const char* ProgressUnit() const override { return "cycles"; }

  std::optional<absl::StatusOr<std::vector<std::string>>> OwnTargets(
      const CLI::App& app, const GlobalFlags& global) override {
    if (app.count("--target") > 0 || !global.targets.empty() || !global.fleet.empty()) {
      return absl::StatusOr<std::vector<std::string>>(absl::InvalidArgumentError(
          "fleet run and fleet status take their targets from FILE: no --target, --targets or "
          "--fleet"));
    }
    absl::StatusOr<std::string> text = ReadFlagFile("fleet run", file_);
    if (!text.ok()) return absl::StatusOr<std::vector<std::string>>(text.status());
    absl::StatusOr<std::vector<FleetStage>> stages = ParseFleetStages(*text);
    if (!stages.ok()) {
      return absl::StatusOr<std::vector<std::string>>(absl::InvalidArgumentError(
          absl::StrCat("'", file_, "': ", stages.status().message())));
    }
    stages_ = *std::move(stages);
    std::vector<std::string> targets;
    for (const FleetStage& stage : stages_) targets.push_back(stage.target);
    return absl::StatusOr<std::vector<std::string>>(std::move(targets));
  }

  std::string Label(size_t slot, const std::vector<std::string>&) const override {
    return absl::StrCat(stages_[slot].name, ": ");
  }

  absl::StatusOr<TargetCall> Prepare(const VerbContext& context) override {
    if (status_->parsed()) {
      return TargetCall([this, &context](v1::Motion::StubInterface* stub, size_t slot) {
        v1::ListRunsRequest request;
        request.set_limit(50);
        const std::string axis = stages_[slot].flags.axis;
        return UnaryResult<v1::ListRunsResponse>(
            context.options, context.Output(slot, Label(slot, context.targets)), false,
            [&](v1::ListRunsResponse* r) { return CallListRuns(stub, request, context.options, r); },
            [axis](const v1::ListRunsResponse& r) {
              // The newest run on the stage's axis (any, when it names none).
              for (const v1::Run& run : r.runs()) {
                if (axis.empty() || run.axis() == axis) return RunsTable({run});
              }
              return RunsTable({});
            });
      });
    }
    std::vector<v1::ExecuteRequest> requests;
    for (size_t i = 0; i < stages_.size(); ++i) {
      absl::StatusOr<v1::ExecuteRequest> request = BuildExecuteRequest(stages_[i].flags);
      if (!request.ok()) {
        return absl::InvalidArgumentError(absl::StrCat(file_, ": stages[", i, "] (",
                                                       stages_[i].name,
                                                       "): ", request.status().message()));
      }
      requests.push_back(*std::move(request));
    }
    return TargetCall([this, &context, requests](v1::Motion::StubInterface* stub, size_t slot) {
      return RunExecute(stub, requests[slot], context.options,
                        context.Output(slot, Label(slot, context.targets)),
                        context.env.execute_options);
    });
  }

  // A fleet's stages by name (two stages may share a server).
  void Relabel(std::vector<TargetResult>& results) const override {
    for (size_t i = 0; i < stages_.size() && i < results.size(); ++i) {
      if (stages_[i].name != stages_[i].target) {
        results[i].target = absl::StrCat(stages_[i].name, "@", stages_[i].target);
      }
    }
  }

 private:
  CLI::App* command_ = nullptr;
  CLI::App* status_ = nullptr;
  std::string file_;
  std::vector<FleetStage> stages_;
};

}  // namespace

std::unique_ptr<Verb> MakeFleetRunVerb() { return std::make_unique<FleetRunVerb>(); }

}  // namespace shuttle::cli
