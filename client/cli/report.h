// Aggregation of per-target results into the command's output: stdout gets
// the results (text, JSON or CSV), stderr every failure and note, per target.
#pragma once

#include <ostream>
#include <vector>

#include "cli/target_result.h"

namespace shuttle::cli {

// Writes `results` and returns the combined exit code (CombineExitCodes).
//
// One target: the result as is (JSON: the message exactly; text: a record
// as "column value" lines, other tables aligned; CSV: header and rows).
// Several targets: text and CSV get one table with `target` and `status`
// columns first (a failed target is a row with its status and nothing else);
// JSON is an array of {"target", "exit_code", "result"} or
// {"target", "exit_code", "error": {"code", "message", "field_violations"}}.
// Failures always also go to stderr as "shuttlectl: TARGET: CODE: message"
// plus one "  field F: description" line per BadRequest violation.
int WriteResults(const std::vector<TargetResult>& results, OutputFormat format, std::ostream& out,
                 std::ostream& err);

// Returns the `status` column of a result: ok, a gRPC code name, incomplete,
// points_failed, interrupted or error.
const char* StatusLabel(const TargetResult& result);

}  // namespace shuttle::cli
