// shuttlectl calibrations: the saved calibrations, newest first.
#include "cli/format.h"
#include "cli/verbs/verbs.h"

namespace shuttle::cli {
namespace {

class CalibrationsVerb final : public Verb {
 public:
  void Define(CLI::App& app) override {
    command_ = app.add_subcommand("calibrations", "the saved calibrations, newest first");
    command_->add_option("--axis", axis_, "only this axis");
  }
  bool Chosen() const override { return command_->parsed(); }

  absl::StatusOr<TargetCall> Prepare(const VerbContext& context) override {
    v1::ListCalibrationsRequest request;
    request.set_axis(axis_);
    return TargetCall([this, &context, request](v1::Motion::StubInterface* stub, size_t slot) {
      return UnaryResult<v1::ListCalibrationsResponse>(
          context.options, context.Output(slot, Label(slot, context.targets)), false,
          [&](v1::ListCalibrationsResponse* r) {
            // Every page, into one response.
            v1::ListCalibrationsRequest page = request;
            while (true) {
              v1::ListCalibrationsResponse one;
              const grpc::Status status = CallListCalibrations(stub, page, context.options, &one);
              if (!status.ok()) return status;
              for (v1::Calibration& c : *one.mutable_calibrations()) {
                *r->add_calibrations() = std::move(c);
              }
              if (one.next_page_token().empty()) return status;
              page.set_page_token(one.next_page_token());
            }
          },
          [](const v1::ListCalibrationsResponse& r) { return CalibrationsTable(r); });
    });
  }

 private:
  CLI::App* command_ = nullptr;
  std::string axis_;
};

}  // namespace

std::unique_ptr<Verb> MakeCalibrationsVerb() { return std::make_unique<CalibrationsVerb>(); }

}  // namespace shuttle::cli
