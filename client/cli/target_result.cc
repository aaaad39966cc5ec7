// Exit codes and info lines of one target's result.
#include "cli/target_result.h"

#include "absl/strings/str_cat.h"
#include "cli/exit_codes.h"

namespace shuttle::cli {

void SetExitFromStatus(const CallOptions& options, TargetResult* result) {
  const bool by_user = options.cancel != nullptr && options.cancel->cancelled() &&
                       result->status.error_code() == grpc::StatusCode::CANCELLED;
  result->exit_code = by_user ? kExitInterrupted : ExitCodeForStatus(result->status);
}

void Log(const TargetOutput& output, const std::string& line) {
  if (output.progress != nullptr) output.progress->Log(absl::StrCat(output.label, line));
}

}  // namespace shuttle::cli
