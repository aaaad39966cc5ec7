// shuttlectl: the global flags, the verbs' subcommands (cli/verbs/, one file
// each), the targets, the fan-out and the report.
#include "cli/app.h"

#include <CLI/CLI.hpp>
#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/str_cat.h"
#include "cli/exit_codes.h"
#include "cli/flags.h"
#include "cli/progress.h"
#include "cli/report.h"
#include "cli/targets.h"
#include "cli/units.h"
#include "cli/verbs/verbs.h"

namespace shuttle::cli {
namespace {

constexpr double kDefaultUnaryDeadlineS = 30.0;

// Returns the stub factory of the flags: TLS when any --tls* flag is given,
// otherwise `fallback` (insecure, or the test's).
absl::StatusOr<StubFactory> BuildStubFactory(const GlobalFlags& flags,
                                             const StubFactory& fallback) {
  const bool tls = flags.tls || !flags.tls_ca.empty() || !flags.tls_cert.empty() ||
                   !flags.tls_key.empty() || !flags.tls_server_name.empty();
  if (!tls) return fallback;
  if (flags.tls_cert.empty() != flags.tls_key.empty()) {
    return absl::InvalidArgumentError("--tls-cert and --tls-key go together (mTLS)");
  }
  TlsOptions options;
  options.server_name = flags.tls_server_name;
  const std::pair<const char*, std::pair<const std::string*, std::string*>> files[] = {
      {"--tls-ca", {&flags.tls_ca, &options.root_certs}},
      {"--tls-cert", {&flags.tls_cert, &options.cert_chain}},
      {"--tls-key", {&flags.tls_key, &options.private_key}}};
  for (const auto& [flag, paths] : files) {
    if (paths.first->empty()) continue;
    absl::StatusOr<std::string> text = ReadFlagFile(flag, *paths.first);
    if (!text.ok()) return text.status();
    *paths.second = *std::move(text);
  }
  return TlsStubFactory(options);
}

// Builds the call options of a command: --deadline, or the default of its kind.
absl::StatusOr<CallOptions> BuildCallOptions(const GlobalFlags& flags, bool streaming,
                                             CancelRegistry* cancel) {
  CallOptions options;
  options.cancel = cancel;
  options.token = flags.token;
  if (!flags.deadline.empty()) {
    absl::StatusOr<double> seconds = ParseQuantity(flags.deadline, Quantity::kDurationS);
    if (!seconds.ok()) {
      return absl::InvalidArgumentError(absl::StrCat("--deadline: ", seconds.status().message()));
    }
    if (*seconds > 0.0) options.deadline = std::chrono::duration<double>(*seconds);
  } else if (!streaming) {
    options.deadline = std::chrono::duration<double>(kDefaultUnaryDeadlineS);
  }
  return options;
}

}  // namespace

int RunShuttlectl(const std::vector<std::string>& args, const AppEnvironment& env) {
  std::ostream& out = *env.out;
  std::ostream& err = *env.err;
  CLI::App app{
      "shuttlectl: plan, execute and sweep reciprocating motion on shuttle stages.\n"
      "Numbers take a unit, e.g. 4cm, 2hz, 40lb, 3000rpm (the first unit in [brackets] is the "
      "wire's); only 0 and durations in seconds [s] may be bare.",
      "shuttlectl"};
  app.fallthrough();
  app.require_subcommand(1);
  app.footer(absl::StrCat(
      "\nSeveral stages: --targets a:50051,b:50051 or --fleet FILE (one host:port per line,\n"
      "'#' comments) runs the call on all at once; results get a target column / field.\n\n",
      ExitCodeHelp()));

  GlobalFlags global;
  app.add_option("--target", global.target, "server host:port")->capture_default_str();
  app.add_option("--targets", global.targets, "comma-separated host:port list (fan-out)");
  app.add_option("--fleet", global.fleet, "file of host:port lines (fan-out)");
  CLI::Option* json = app.add_flag("--json", global.json, "proto3 JSON (proto field names)");
  CLI::Option* csv = app.add_flag("--csv", global.csv, "CSV with a header line");
  json->excludes(csv);
  app.add_option("--deadline", global.deadline,
                 UnitHelp("per-call deadline, 0: none (default 30s unary, none for streams)",
                          Quantity::kDurationS));
  app.add_flag("--no-progress", global.no_progress, "no progress bar even on a terminal");
  app.add_option("--token", global.token, "bearer token for the server's roles (observe / operate)")
      ->envname("SHUTTLE_TOKEN");
  app.add_flag("--tls", global.tls, "TLS with the system's roots");
  app.add_option("--tls-ca", global.tls_ca, "TLS: PEM file of the CA that signed the server");
  app.add_option("--tls-cert", global.tls_cert, "mTLS: PEM file of the client certificate");
  app.add_option("--tls-key", global.tls_key, "mTLS: PEM file of the client's private key");
  app.add_option("--tls-server-name", global.tls_server_name,
                 "TLS: the name to expect in the server's certificate");

  const std::vector<std::unique_ptr<Verb>> verbs = AllVerbs();
  for (const std::unique_ptr<Verb>& verb : verbs) verb->Define(app);

  std::vector<const char*> argv;
  for (const std::string& arg : args) argv.push_back(arg.c_str());
  try {
    app.parse(static_cast<int>(argv.size()), argv.data());
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e, out, err);
    return code == 0 ? kExitOk : kExitUsage;
  }
  const auto usage = [&](const absl::Status& status) {
    err << "shuttlectl: " << status.message() << "\n";
    return kExitUsage;
  };
  Verb* verb = nullptr;
  for (const std::unique_ptr<Verb>& v : verbs) {
    if (v->Chosen()) verb = v.get();
  }
  if (verb == nullptr) {
    err << "shuttlectl: no command given\n" << app.help();
    return kExitUsage;
  }

  absl::StatusOr<std::vector<std::string>> targets =
      ResolveTargets(global.target, app.count("--target") > 0, global.targets, global.fleet);
  if (std::optional<absl::StatusOr<std::vector<std::string>>> own = verb->OwnTargets(app, global)) {
    targets = *std::move(own);
  }
  if (!targets.ok()) return usage(targets.status());
  absl::StatusOr<CallOptions> options = BuildCallOptions(global, verb->Streaming(), env.cancel);
  if (!options.ok()) return usage(options.status());
  const OutputFormat format =
      global.json ? OutputFormat::kJson : (global.csv ? OutputFormat::kCsv : OutputFormat::kText);
  // Rows streamed to a terminal would cross the bar.
  const bool rows_on_terminal = verb->StreamsRows(targets->size()) && env.stdout_is_terminal;
  Progress progress(&err, env.stderr_is_terminal && !global.no_progress && !rows_on_terminal,
                    targets->size(), verb->ProgressUnit());
  const VerbContext context{global, *options, format, progress, *targets, env};
  absl::StatusOr<TargetCall> call = verb->Prepare(context);
  if (!call.ok()) return usage(call.status());

  absl::StatusOr<StubFactory> factory = BuildStubFactory(global, env.stub_factory);
  if (!factory.ok()) return usage(factory.status());
  std::vector<TargetResult> results = FanOut(*targets, *factory, *call);
  progress.Finish();
  verb->Relabel(results);
  return WriteResults(results, format, out, err);
}

}  // namespace shuttle::cli
