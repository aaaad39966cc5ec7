// shuttlectl describe: an axis, its resolved stage and its state.
#include "cli/format.h"
#include "cli/verbs/verbs.h"

namespace shuttle::cli {
namespace {

class DescribeVerb final : public Verb {
 public:
  void Define(CLI::App& app) override {
    command_ = app.add_subcommand("describe", "an axis, its resolved stage and state");
    command_->add_option("--axis", axis_, "axis name (default: the first)");
  }
  bool Chosen() const override { return command_->parsed(); }

  absl::StatusOr<TargetCall> Prepare(const VerbContext& context) override {
    v1::DescribeStageRequest request;
    request.set_axis(axis_);
    return TargetCall([this, &context, request](v1::Motion::StubInterface* stub, size_t slot) {
      return RunDescribe(stub, request, context.options,
                         context.Output(slot, Label(slot, context.targets)));
    });
  }

 private:
  CLI::App* command_ = nullptr;
  std::string axis_;
};

}  // namespace

TargetResult RunDescribe(v1::Motion::StubInterface* stub, const v1::DescribeStageRequest& request,
                         const CallOptions& options, const TargetOutput& output) {
  return UnaryResult<v1::StageDescription>(
      options, output, true,
      [&](v1::StageDescription* r) { return CallDescribeStage(stub, request, options, r); },
      [](const v1::StageDescription& r) { return StageTable(r); });
}

std::unique_ptr<Verb> MakeDescribeVerb() { return std::make_unique<DescribeVerb>(); }

}  // namespace shuttle::cli
