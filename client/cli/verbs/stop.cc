// shuttlectl stop: stop an axis (ramp, abrupt, e-stop), or clear its latch.
#include "cli/format.h"
#include "cli/verbs/verbs.h"

namespace shuttle::cli {
namespace {

class StopVerb final : public Verb {
 public:
  void Define(CLI::App& app) override {
    command_ = app.add_subcommand("stop", "stop an axis, or clear its fault / e-stop latch");
    command_->add_option("--axis", axis_, "axis name (default: the first)");
    command_->add_option("--kind", kind_, "ramp (default), abrupt or estop (latches)");
    command_->add_flag("--clear", clear_, "clear a fault or e-stop latch instead of stopping");
  }
  bool Chosen() const override { return command_->parsed(); }

  absl::StatusOr<TargetCall> Prepare(const VerbContext& context) override {
    absl::StatusOr<v1::StopRequest> request = BuildStopRequest(axis_, kind_, clear_);
    if (!request.ok()) return request.status();
    return TargetCall([this, &context, request = *request](v1::Motion::StubInterface* stub,
                                                           size_t slot) {
      return UnaryResult<v1::StopResponse>(
          context.options, context.Output(slot, Label(slot, context.targets)), true,
          [&](v1::StopResponse* r) { return CallStop(stub, request, context.options, r); },
          [](const v1::StopResponse& r) { return StopTable(r); });
    });
  }

 private:
  CLI::App* command_ = nullptr;
  std::string axis_;
  std::string kind_;
  bool clear_ = false;
};

}  // namespace

std::unique_ptr<Verb> MakeStopVerb() { return std::make_unique<StopVerb>(); }

}  // namespace shuttle::cli
