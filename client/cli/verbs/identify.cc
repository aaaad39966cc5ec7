// shuttlectl identify: fit inertia and friction to a run's telemetry.
#include "cli/format.h"
#include "cli/verbs/verbs.h"

namespace shuttle::cli {
namespace {

class IdentifyVerb final : public Verb {
 public:
  void Define(CLI::App& app) override {
    command_ = app.add_subcommand(
        "identify",
        "fit inertia, viscous and Coulomb friction to a run's telemetry, and compare the rate "
        "predicted with them and with the configured model against the measured");
    command_->add_option("RUN_ID", run_id_, "run id (see `shuttlectl runs list`)")->required();
    command_->add_option("--half-window", half_window_,
                         "smoothing half window [samples], [2, 1000]; 0: 2");
    command_->add_option("--outlier-sigma", outlier_sigma_,
                         "drop residuals past this many RMS and refit, 0 or [1, 100]; default 0 "
                         "(no trimming)");
    command_->add_option("--min-speed-fraction", min_speed_fraction_,
                         "leave out samples slower than this share of the peak speed, [0, 1); "
                         "default 0.05");
  }
  bool Chosen() const override { return command_->parsed(); }

  absl::StatusOr<TargetCall> Prepare(const VerbContext& context) override {
    v1::IdentifyRequest request;
    request.set_run_id(run_id_);
    request.set_half_window(half_window_);
    // Sent only when given: the server's defaults otherwise.
    if (command_->count("--min-speed-fraction") > 0) {
      request.set_min_speed_fraction(min_speed_fraction_);
    }
    if (command_->count("--outlier-sigma") > 0) request.set_outlier_sigma(outlier_sigma_);
    return TargetCall([this, &context, request](v1::Motion::StubInterface* stub, size_t slot) {
      return UnaryResult<v1::IdentifyResponse>(
          context.options, context.Output(slot, Label(slot, context.targets)), true,
          [&](v1::IdentifyResponse* r) { return CallIdentify(stub, request, context.options, r); },
          [](const v1::IdentifyResponse& r) { return IdentifyTable(r); });
    });
  }

 private:
  CLI::App* command_ = nullptr;
  std::string run_id_;
  int half_window_ = 0;
  double outlier_sigma_ = 0.0;
  double min_speed_fraction_ = 0.0;
};

}  // namespace

std::unique_ptr<Verb> MakeIdentifyVerb() { return std::make_unique<IdentifyVerb>(); }

}  // namespace shuttle::cli
