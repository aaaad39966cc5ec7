// shuttlectl plan: a motion's plan, led by its recommendation.
#include "absl/strings/str_cat.h"
#include "cli/format.h"
#include "cli/verbs/verbs.h"

namespace shuttle::cli {
namespace {

class PlanVerb final : public Verb {
 public:
  void Define(CLI::App& app) override {
    command_ = app.add_subcommand(
        "plan",
        "plan a motion: --stroke (max rate), --rate (stroke for a rate), both (fixed "
        "rate), or --predict with vendor settings");
    AddStageFlags(command_, &flags_.stage);
    AddOptionFlags(command_, &flags_.options);
    AddMotionFlags(command_, &flags_.goal);
    command_->add_option(
        "--profile", flags_.goal.profile,
        "fixed rate: a profile the settings follow (trapezoidal, triangular, quintic, sinusoidal, "
        "cycloidal); without it the servo's own move is planned and the trapezoidal profile "
        "reported beside it");
    command_->add_option("--ramp-fraction", flags_.goal.ramp_fraction,
                         "fixed rate, trapezoidal: (0, 0.25]; default 0.125");
    command_->add_flag(
        "--predict", flags_.goal.predict,
        "predict the rate of vendor settings (--counts, --vel-limit, --acc-limit, --dwell)");
    command_->add_flag("--trajectory", trajectory_, "print the sampled trajectory (text, CSV)");
    command_->add_flag("--details", details_,
                       "text, CSV: after the recommendation, every rate, setting and report of "
                       "the plan (JSON always has them)");
    command_->add_flag("--omit-trajectory", flags_.omit_trajectory,
                       "leave the sampled trajectories out of the response");
    command_->add_option("--axis", flags_.axis,
                         "plan for this axis: its stage and load, drive timing, tracking limit "
                         "and latest saved calibration (give no stage flags with it)");
  }
  bool Chosen() const override { return command_->parsed(); }

  absl::StatusOr<TargetCall> Prepare(const VerbContext& context) override {
    flags_.omit_trajectory =
        flags_.omit_trajectory || (context.format != OutputFormat::kJson && !trajectory_);
    absl::StatusOr<v1::PlanRequest> request = BuildPlanRequest(flags_);
    if (!request.ok()) return request.status();
    return TargetCall([this, &context, request = *request](v1::Motion::StubInterface* stub,
                                                           size_t slot) {
      const TargetOutput output = context.Output(slot, Label(slot, context.targets));
      return UnaryResult<v1::PlanResponse>(
          context.options, output, !trajectory_,
          [&](v1::PlanResponse* r) { return CallPlan(stub, request, context.options, r); },
          [&](const v1::PlanResponse& r) {
            return trajectory_ ? TrajectoryTable(r) : PlanTable(r, details_);
          });
    });
  }

 private:
  CLI::App* command_ = nullptr;
  PlanFlags flags_;
  bool trajectory_ = false;
  bool details_ = false;
};

}  // namespace

std::unique_ptr<Verb> MakePlanVerb() { return std::make_unique<PlanVerb>(); }

}  // namespace shuttle::cli
