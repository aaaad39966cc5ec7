// shuttlectl runs list | get | cycles: the run records.
#include "absl/strings/str_cat.h"
#include "cli/format.h"
#include "cli/verbs/verbs.h"
#include "shuttle/wire/enum_label.h"

namespace shuttle::cli {
namespace {

class RunsVerb final : public Verb {
 public:
  void Define(CLI::App& app) override {
    CLI::App* runs = app.add_subcommand("runs", "run records");
    runs->require_subcommand(1);
    list_ = runs->add_subcommand("list", "runs, newest first");
    list_->add_option("--limit", limit_, "at most this many (0: 50)");
    list_->add_option("--state", state_,
                      absl::StrCat("one of ", wire::EnumLabels(v1::RunState_descriptor())));
    get_ = runs->add_subcommand("get", "one run; --telemetry for its samples");
    get_->add_option("ID", run_id_, "run id")->required();
    get_->add_flag("--telemetry", telemetry_, "print the run's telemetry samples");
    cycles_ = runs->add_subcommand("cycles", "one run's cycle rows (live while it runs)");
    cycles_->add_option("ID", run_id_, "run id")->required();
    cycles_->add_option("--from-cycle", from_cycle_, "the first row, 1-based")
        ->check(CLI::PositiveNumber);
  }
  bool Chosen() const override { return list_->parsed() || get_->parsed() || cycles_->parsed(); }

  absl::StatusOr<TargetCall> Prepare(const VerbContext& context) override {
    if (cycles_->parsed()) {
      v1::ListCyclesRequest request;
      request.set_run_id(run_id_);
      request.set_start_cycle(from_cycle_);
      return TargetCall([this, &context, request](v1::Motion::StubInterface* stub, size_t slot) {
        return UnaryResult<v1::ListCyclesResponse>(
            context.options, context.Output(slot, Label(slot, context.targets)), false,
            [&](v1::ListCyclesResponse* r) {
              return CallListCycles(stub, request, context.options, r);
            },
            [](const v1::ListCyclesResponse& r) {
              return CyclesTable(
                  std::vector<v1::CycleCompleted>(r.cycles().begin(), r.cycles().end()));
            });
      });
    }
    if (get_->parsed()) {
      v1::GetRunRequest request;
      request.set_run_id(run_id_);
      request.set_include_telemetry(telemetry_);
      return TargetCall([this, &context, request](v1::Motion::StubInterface* stub, size_t slot) {
        return UnaryResult<v1::Run>(
            context.options, context.Output(slot, Label(slot, context.targets)),
            !request.include_telemetry(),
            [&](v1::Run* r) { return CallGetRun(stub, request, context.options, r); },
            [&](const v1::Run& r) {
              return request.include_telemetry() ? TelemetryTable(r) : RunsTable({r});
            });
      });
    }
    v1::ListRunsRequest request;
    request.set_limit(limit_);
    if (!state_.empty()) {
      const google::protobuf::EnumValueDescriptor* state =
          wire::EnumValueOfLabel(v1::RunState_descriptor(), state_);
      if (state == nullptr || state->number() == 0) {
        return absl::InvalidArgumentError(
            absl::StrCat("--state '", state_, "': not a run state; one of ",
                         wire::EnumLabels(v1::RunState_descriptor())));
      }
      request.set_state(static_cast<v1::RunState>(state->number()));
    }
    return TargetCall([this, &context, request](v1::Motion::StubInterface* stub, size_t slot) {
      return UnaryResult<v1::ListRunsResponse>(
          context.options, context.Output(slot, Label(slot, context.targets)), false,
          [&](v1::ListRunsResponse* r) { return CallListRuns(stub, request, context.options, r); },
          [](const v1::ListRunsResponse& r) {
            return RunsTable(std::vector<v1::Run>(r.runs().begin(), r.runs().end()));
          });
    });
  }

 private:
  CLI::App* list_ = nullptr;
  CLI::App* get_ = nullptr;
  CLI::App* cycles_ = nullptr;
  int64_t from_cycle_ = 1;
  int limit_ = 0;
  std::string state_;
  std::string run_id_;
  bool telemetry_ = false;
};

}  // namespace

std::unique_ptr<Verb> MakeRunsVerb() { return std::make_unique<RunsVerb>(); }

}  // namespace shuttle::cli
