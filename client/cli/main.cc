// shuttlectl's entry point: Ctrl-C handling, then the CLI (cli/app.h).
#include <unistd.h>

#include <iostream>
#include <string>
#include <vector>

#include "cli/app.h"
#include "cli/cancel.h"

int main(int argc, char** argv) {
  shuttle::cli::CancelRegistry cancel;
  shuttle::cli::InstallInterruptHandler(&cancel);
  shuttle::cli::AppEnvironment env;
  env.cancel = &cancel;
  env.stderr_is_terminal = isatty(STDERR_FILENO) == 1;
  env.stdout_is_terminal = isatty(STDOUT_FILENO) == 1;
  return shuttle::cli::RunShuttlectl(std::vector<std::string>(argv, argv + argc), env);
}
