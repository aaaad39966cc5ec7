// The flags several commands share (the stage, the plan's options, the
// motion's goal), the global flags, and reading a file a flag names.
#pragma once

#include <CLI/CLI.hpp>

#include <string>

#include "absl/status/statusor.h"
#include "cli/requests.h"
#include "cli/units.h"

namespace shuttle::cli {

// The flags before the command: where to, how (TLS, token), output format.
struct GlobalFlags {
  std::string target = "127.0.0.1:50051";
  std::string targets;
  std::string fleet;
  bool json = false;
  bool csv = false;
  std::string deadline;
  bool no_progress = false;
  std::string token;
  bool tls = false;
  std::string tls_ca;
  std::string tls_cert;
  std::string tls_key;
  std::string tls_server_name;
};

// A flag's help with its quantity's units: "what [m; m, cm, mm, in]".
std::string UnitHelp(const char* what, Quantity quantity);

// [bytes] The largest file a flag names (a certificate, a key, a fleet file).
inline constexpr size_t kMaxFlagFileBytes = 1 << 20;

// The file `flag` names (a regular file of at most kMaxFlagFileBytes).
absl::StatusOr<std::string> ReadFlagFile(const char* flag, const std::string& path);

// --stage, --motor, --load and the stage model's overrides.
void AddStageFlags(CLI::App* command, StageFlags* flags);
// --mode, --torque-level, --nodes, the dwell and the drive timing, the
// report models, --tracking-limit.
void AddOptionFlags(CLI::App* command, PlanOptionFlags* flags);
// --stroke, --rate, the vendor settings, --allow-shorter-stroke, --duty.
void AddMotionFlags(CLI::App* command, GoalFlags* goal);

}  // namespace shuttle::cli
