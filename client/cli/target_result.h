// What a command gives back for one target (TargetResult), where its output
// goes (TargetOutput: the one format asked for, and the progress bar), and
// the helper a unary command is made of: call, exit code, then only the
// output format asked for.
#pragma once

#include <grpcpp/support/status.h>

#include <cstddef>
#include <string>
#include <vector>

#include "cli/calls.h"
#include "cli/format.h"
#include "cli/progress.h"
#include "cli/table.h"

namespace shuttle::cli {

enum class OutputFormat { kText, kJson, kCsv };

// The outcome of one command on one target.
struct TargetResult {
  std::string target;
  grpc::Status status;             // the call's (OK when it succeeded)
  int exit_code = 0;               // ExitCode for this target alone
  std::string json;                // the result as JSON (format kJson); empty: none
  Table table;                     // the result for text and CSV; empty: none
  bool record = false;             // the table is one record (text: "column value" lines)
  std::vector<std::string> notes;  // lines for stderr: warnings, early stops
  bool streamed = false;           // the output was written while the call ran
};

// Where one target's output goes: `format` is the only one built;
// `progress` may be null, `slot` is this target's slot in it, `label`
// prefixes its info lines.
struct TargetOutput {
  OutputFormat format = OutputFormat::kText;
  Progress* progress = nullptr;
  size_t slot = 0;
  std::string label;
};

// Sets the exit code of a finished call from its status (and the user's Ctrl-C).
void SetExitFromStatus(const CallOptions& options, TargetResult* result);

// An info line for the target, above the progress bar (none without one).
void Log(const TargetOutput& output, const std::string& line);

// Sets `result`'s output of `message`: its JSON, or the table `to_table`
// makes, as the format asks.
template <typename Message, typename ToTable>
void SetOutput(const TargetOutput& output, const Message& message, ToTable to_table,
               TargetResult& result) {
  if (output.format == OutputFormat::kJson) {
    result.json = MessageJson(message);
  } else {
    result.table = to_table(message);
  }
}

// A unary command: `call` fills the response; on success its output.
template <typename Response, typename Call, typename ToTable>
TargetResult UnaryResult(const CallOptions& options, const TargetOutput& output, bool record,
                         Call call, ToTable to_table) {
  TargetResult result;
  result.record = record;
  Response response;
  result.status = call(&response);
  SetExitFromStatus(options, &result);
  if (result.status.ok()) SetOutput(output, response, to_table, result);
  return result;
}

}  // namespace shuttle::cli
