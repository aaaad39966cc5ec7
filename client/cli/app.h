// shuttlectl's command line: the global flags, the verbs (cli/verbs/, one
// file each), fan-out over targets and the report. main() only adds signal
// handling.
#pragma once

#include <iostream>
#include <ostream>
#include <string>
#include <vector>

#include "cli/cancel.h"
#include "cli/fanout.h"
#include "cli/verbs/verbs.h"

namespace shuttle::cli {

// What shuttlectl runs against; tests substitute streams and stubs.
struct AppEnvironment {
  std::ostream* out = &std::cout;
  std::ostream* err = &std::cerr;
  StubFactory stub_factory = InsecureStubFactory();
  CancelRegistry* cancel = nullptr;  // Ctrl-C; may be null
  bool stderr_is_terminal = false;   // draw progress bars
  bool stdout_is_terminal = false;   // rows streamed there would cross the bar
  ExecuteOptions execute_options;
};

// Runs shuttlectl with `args` (args[0] is the program name) and returns its
// exit code (see exit_codes.h).
int RunShuttlectl(const std::vector<std::string>& args, const AppEnvironment& env);

}  // namespace shuttle::cli
