// shuttlectl's exit codes: one table, used by every command and documented in
// client/cli/README.md and `shuttlectl --help`.
#pragma once

#include <grpcpp/support/status.h>

#include <vector>

namespace shuttle::cli {

enum ExitCode : int {
  kExitOk = 0,             // every target succeeded
  kExitInternal = 1,       // a client-side failure or a malformed reply
  kExitUsage = 2,          // bad flags, units or fleet file; nothing was sent
  kExitMixed = 3,          // several targets failed, with different exit codes
  kExitRunIncomplete = 4,  // Execute ended with stop_reason other than "completed"
  kExitPointsFailed = 5,   // Sweep finished, but some points carry an error
  kExitGrpcBase = 20,      // 20 + the gRPC status code of a failed call (21..36)
  kExitInterrupted = 130,  // Ctrl-C (SIGINT) or SIGTERM cancelled the call
};

// Returns the exit code of a failed call: 20 + code (e.g. 23 INVALID_ARGUMENT,
// 34 UNAVAILABLE); kExitOk for OK.
int ExitCodeForStatus(const grpc::Status& status);

// Combines the exit codes of several targets: kExitOk if all are, the one
// non-zero code if the failures share it, kExitMixed otherwise.
int CombineExitCodes(const std::vector<int>& codes);

// Returns the exit code table as help text, one code per line.
const char* ExitCodeHelp();

}  // namespace shuttle::cli
