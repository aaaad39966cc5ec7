// shuttlectl execute: a motion on an axis, streamed, ending with its summary.
#include <algorithm>
#include <chrono>
#include <optional>
#include <thread>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "cli/app.h"
#include "cli/exit_codes.h"
#include "cli/format.h"
#include "cli/verbs/verbs.h"
#include "shuttle/wire/enum_label.h"

namespace shuttle::cli {
namespace {

// After a cancelled Execute: polls GetRun until the run is no longer running
// and returns its summary, if it has one within `wait_s`.
std::optional<v1::ExecuteSummary> FetchSummaryAfterCancel(v1::Motion::StubInterface* stub,
                                                          const std::string& run_id, double wait_s,
                                                          const std::string& token) {
  const auto until = std::chrono::steady_clock::now() +
                     std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                         std::chrono::duration<double>(wait_s));
  CallOptions options;  // not registered: the user's Ctrl-C must not cancel this one
  options.token = token;
  options.deadline = std::chrono::duration<double>(2.0);
  v1::GetRunRequest request;
  request.set_run_id(run_id);
  while (true) {
    v1::Run run;
    const grpc::Status status = CallGetRun(stub, request, options, &run);
    if (status.ok() && run.state() != v1::RUN_STATE_RUNNING && run.has_summary())
      return run.summary();
    if (std::chrono::steady_clock::now() >= until) return std::nullopt;
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
}

class ExecuteVerb final : public Verb {
 public:
  void Define(CLI::App& app) override {
    command_ = app.add_subcommand(
        "execute",
        "run a motion on an axis: vendor settings (--counts, --vel-limit, --acc-limit) "
        "or a plan (--stroke [--rate max], or --rate HZ); Ctrl-C stops it");
    AddStageFlags(command_, &flags_.plan.stage);
    AddOptionFlags(command_, &flags_.plan.options);
    AddMotionFlags(command_, &flags_.plan.goal);
    command_->add_option("--axis", flags_.axis, "axis name (default: the server's first)");
    command_->add_option("--cycles", flags_.cycles, "out-and-back repetitions, required");
    command_->add_option("--telemetry-rate", flags_.telemetry_rate,
                         UnitHelp("telemetry rate, default the axis's", Quantity::kRate));
    command_->add_option("--idempotency-key", flags_.idempotency_key,
                         "a retry with the same key returns the same run");
    command_->add_option("--stop-if-rate-drift", flags_.stop_if_rate_drift,
                         "stop when the mean rate of the last --drift-baseline cycles drifts "
                         "this far from that of the first ones (5% or 0.05)");
    command_->add_option("--drift-baseline", flags_.drift_baseline,
                         "cycles in the drift's two windows (default 100)");
    command_->add_option("--stop-if-following-error", flags_.stop_if_following_error,
                         UnitHelp("stop when a cycle's following error passes this",
                                  Quantity::kLength));
    command_->add_option("--stop-if-peak-torque", flags_.stop_if_peak_torque,
                         UnitHelp("stop when a cycle's peak torque passes this",
                                  Quantity::kTorque));
    command_->add_option("--max-duration", flags_.max_duration,
                         UnitHelp("stop after this much motion", Quantity::kDurationS));
    command_->add_option("--stop-if-rms-over-rated", flags_.stop_if_rms_over_rated,
                         UnitHelp("stop once cycles over the motor's rated torque (RMS, at their "
                                  "RMS speed) have run this long in a row",
                                  Quantity::kDurationS));
    command_->add_flag("--keep-all-telemetry", flags_.keep_all_telemetry,
                       "record every sample of every cycle (default: the first 100 cycles, "
                       "then about 90 a decade, and 2 s around every event)");
    command_->add_option("--full-rate-cycles", flags_.full_rate_cycles,
                         "cycles recorded whole from the first (default 100)");
    command_->add_flag("--detach", flags_.detach,
                       "the server owns the run: print its id and return (watch it with "
                       "`runs watch ID`, stop it with `runs stop ID`)");
  }
  bool Chosen() const override { return command_->parsed(); }
  bool Streaming() const override { return true; }
  const char* ProgressUnit() const override { return "cycles"; }

  absl::StatusOr<TargetCall> Prepare(const VerbContext& context) override {
    absl::StatusOr<v1::ExecuteRequest> request = BuildExecuteRequest(flags_);
    if (!request.ok()) return request.status();
    return TargetCall([this, &context, request = *request](v1::Motion::StubInterface* stub,
                                                           size_t slot) {
      return RunExecute(stub, request, context.options,
                        context.Output(slot, Label(slot, context.targets)),
                        context.env.execute_options);
    });
  }

 private:
  CLI::App* command_ = nullptr;
  ExecuteFlags flags_;
};

}  // namespace

TargetResult RunExecute(v1::Motion::StubInterface* stub, const v1::ExecuteRequest& request,
                        const CallOptions& options, const TargetOutput& output,
                        const ExecuteOptions& execute_options) {
  TargetResult result;
  result.record = true;
  std::optional<v1::Accepted> accepted;
  std::optional<v1::ExecuteSummary> summary;
  const uint64_t cycles = static_cast<uint64_t>(std::max(0, request.cycles()));
  result.status = CallExecute(stub, request, options, [&](const v1::ExecuteEvent& event) {
    if (execute_options.on_event) execute_options.on_event(event);
    switch (event.event_case()) {
      case v1::ExecuteEvent::kAccepted:
        accepted = event.accepted();
        Log(output, absl::StrFormat("run %s %s on axis %s: predicted %.4g Hz", accepted->run_id(),
                                      accepted->replayed() ? "replayed" : "accepted",
                                      accepted->axis(), accepted->predicted_cycle_hz()));
        if (output.progress != nullptr) output.progress->Update(output.slot, 0, cycles);
        break;
      case v1::ExecuteEvent::kCycle:
        if (output.progress != nullptr) {
          output.progress->Update(output.slot, static_cast<uint64_t>(event.cycle().cycle()),
                                    cycles);
        }
        break;
      case v1::ExecuteEvent::kSummary:
        summary = event.summary();
        break;
      default:
        break;
    }
  });
  SetExitFromStatus(options, &result);
  if (result.exit_code == kExitInterrupted && !summary.has_value() && accepted.has_value() &&
      !accepted->run_id().empty()) {
    summary = FetchSummaryAfterCancel(stub, accepted->run_id(), execute_options.summary_wait_s,
                                      options.token);
    result.notes.push_back(summary.has_value()
                               ? absl::StrCat("interrupted: run ", accepted->run_id(), " ended '",
                                              wire::EnumLabel(summary->stop_reason()), "' after ",
                                              summary->completed_cycles(), " cycles")
                               : absl::StrCat("interrupted: no summary of run ", accepted->run_id(),
                                              " yet; see `shuttlectl runs get ", accepted->run_id(),
                                              "`"));
  }
  if (result.exit_code == kExitInterrupted && !accepted.has_value()) {
    result.notes.push_back(
        "interrupted before the server accepted the run; had it started, the server stopped it "
        "(see `shuttlectl runs list`)");
  }
  if (request.detach() && accepted.has_value() && result.exit_code == kExitOk) {
    // The call ended once the server took the run: its Accepted is the result.
    SetOutput(output, *accepted, AcceptedTable, result);
    result.notes.push_back(absl::StrCat("run ", accepted->run_id(),
                                        " runs on the server; follow it with `shuttlectl runs "
                                        "watch ", accepted->run_id(), "`"));
    return result;
  }
  if (summary.has_value()) {
    SetOutput(output, *summary, ExecuteSummaryTable, result);
    if (result.exit_code == kExitOk && summary->stop_reason() != v1::STOP_REASON_COMPLETED) {
      result.exit_code = kExitRunIncomplete;
      result.notes.push_back(absl::StrCat(
          "run ", summary->run_id(), " stopped early: ", wire::EnumLabel(summary->stop_reason()),
          summary->detail().empty() ? "" : " (", summary->detail(),
          summary->detail().empty() ? "" : ")"));
    }
  } else if (result.exit_code == kExitOk) {
    result.exit_code = kExitInternal;
    result.notes.push_back("the Execute stream ended without a summary");
  }
  return result;
}

std::unique_ptr<Verb> MakeExecuteVerb() { return std::make_unique<ExecuteVerb>(); }

}  // namespace shuttle::cli
