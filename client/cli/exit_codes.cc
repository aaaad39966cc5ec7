// Exit code mapping and combination across targets.
#include "cli/exit_codes.h"

#include <vector>

namespace shuttle::cli {

int ExitCodeForStatus(const grpc::Status& status) {
  if (status.ok()) return kExitOk;
  return kExitGrpcBase + static_cast<int>(status.error_code());
}

int CombineExitCodes(const std::vector<int>& codes) {
  int combined = kExitOk;
  for (int code : codes) {
    if (code == kExitOk) continue;
    if (combined == kExitOk) {
      combined = code;
    } else if (combined != code) {
      return kExitMixed;
    }
  }
  return combined;
}

const char* ExitCodeHelp() {
  return "Exit codes:\n"
         "  0    success (on every target)\n"
         "  1    client-side failure or malformed reply\n"
         "  2    usage error (flags, units, fleet file); nothing was sent\n"
         "  3    several targets failed with different codes\n"
         "  4    execute: the run ended early (stop_reason not 'completed')\n"
         "  5    sweep: finished, but some points failed (see the error column)\n"
         "  20+N the call failed with gRPC status N: 21 CANCELLED, 22 UNKNOWN,\n"
         "       23 INVALID_ARGUMENT, 24 DEADLINE_EXCEEDED, 25 NOT_FOUND,\n"
         "       29 FAILED_PRECONDITION, 30 ABORTED, 31 OUT_OF_RANGE, 32 UNIMPLEMENTED,\n"
         "       33 INTERNAL, 34 UNAVAILABLE, 36 UNAUTHENTICATED, ...\n"
         "  130  interrupted (Ctrl-C / SIGTERM): the call was cancelled\n";
}

}  // namespace shuttle::cli
