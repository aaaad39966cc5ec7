// shuttlectl calibrate: fit the drive's per-move overhead to a measured rate.
#include "cli/format.h"
#include "cli/verbs/verbs.h"

namespace shuttle::cli {
namespace {

class CalibrateVerb final : public Verb {
 public:
  void Define(CLI::App& app) override {
    command_ = app.add_subcommand(
        "calibrate",
        "fit the drive's per-move overhead to a rate you measured with vendor settings "
        "(--counts, --vel-limit, --acc-limit, --dwell, --measured-rate) and re-predict the other "
        "strokes");
    AddStageFlags(command_, &flags_.stage);
    AddOptionFlags(command_, &flags_.options);
    AddMotionFlags(command_, &flags_.goal);
    command_
        ->add_option("--measured-rate", flags_.measured_rate,
                     UnitHelp("the cycle rate measured with those settings", Quantity::kRate))
        ->type_name("RATE");
    command_->add_option("--strokes", flags_.strokes,
                         UnitHelp("re-predict these strokes (a,b,c or start:stop:step); default "
                                  "the reference strokes",
                                  Quantity::kLength));
    command_->add_option("--axis", flags_.axis,
                         "the axis the settings ran on (its stage and drive timing)");
    command_->add_flag("--save", flags_.save,
                       "save it for --axis (role operate): later executions predict with it");
  }
  bool Chosen() const override { return command_->parsed(); }

  absl::StatusOr<TargetCall> Prepare(const VerbContext& context) override {
    absl::StatusOr<v1::CalibrateRequest> request = BuildCalibrateRequest(flags_);
    if (!request.ok()) return request.status();
    return TargetCall([this, &context, request = *request](v1::Motion::StubInterface* stub,
                                                           size_t slot) {
      return UnaryResult<v1::CalibrateResponse>(
          context.options, context.Output(slot, Label(slot, context.targets)), true,
          [&](v1::CalibrateResponse* r) {
            return CallCalibrate(stub, request, context.options, r);
          },
          [](const v1::CalibrateResponse& r) { return CalibrateTable(r); });
    });
  }

 private:
  CLI::App* command_ = nullptr;
  CalibrateFlags flags_;
};

}  // namespace

std::unique_ptr<Verb> MakeCalibrateVerb() { return std::make_unique<CalibrateVerb>(); }

}  // namespace shuttle::cli
