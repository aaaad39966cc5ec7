// shuttlectl: the CLI11 definition of every subcommand and the glue from
// parsed flags to requests, fan-out and report.
#include "cli/app.h"

#include <CLI/CLI.hpp>
#include <chrono>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/str_cat.h"
#include "cli/exit_codes.h"
#include "cli/fleet_file.h"
#include "cli/progress.h"
#include "cli/report.h"
#include "cli/requests.h"
#include "cli/sweep_writer.h"
#include "cli/targets.h"
#include "cli/units.h"
#include "shuttle/base/bounded_file.h"
#include "shuttle/wire/enum_label.h"

namespace shuttle::cli {
namespace {

constexpr char kDefaultTarget[] = "127.0.0.1:50051";
constexpr double kDefaultUnaryDeadlineS = 30.0;

struct GlobalFlags {
  std::string target = kDefaultTarget;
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

// [bytes] The largest file a flag names (a certificate, a key, a fleet file).
constexpr size_t kMaxFlagFileBytes = 1 << 20;

absl::StatusOr<std::string> ReadFile(const char* flag, const std::string& path) {
  return base::ReadBoundedFile(path, kMaxFlagFileBytes, absl::StrCat(flag, ":"));
}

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
    absl::StatusOr<std::string> text = ReadFile(flag, *paths.first);
    if (!text.ok()) return text.status();
    *paths.second = *std::move(text);
  }
  return TlsStubFactory(options);
}

std::string UnitHelp(const char* what, Quantity quantity) {
  return absl::StrCat(what, " [", CanonicalUnit(quantity), "; ", AcceptedUnits(quantity), "]");
}

void AddStageFlags(CLI::App* command, StageFlags* flags) {
  command->add_option("--stage", flags->stage, "a stage configured on the server");
  command->add_option("--motor", flags->motor, "a motor of the server's catalogue");
  command
      ->add_option("--load", flags->load,
                   UnitHelp("load on the platform, e.g. 40lb", Quantity::kMass))
      ->type_name("MASS");
  // The stage model's overrides (the server's stage otherwise; `describe`
  // prints the effective stage).
  const struct {
    const char* name;
    std::string* value;
    const char* what;
    Quantity quantity;
    const char* type;
  } quantities[] = {
      {"--lead", &flags->lead, "ball-screw lead per revolution, e.g. 10mm", Quantity::kLength,
       "LENGTH"},
      {"--platform-mass", &flags->platform_mass, "moving platform's mass, e.g. 4kg",
       Quantity::kMass, "MASS"},
      {"--screw-diameter", &flags->screw_diameter, "ball-screw diameter, e.g. 16mm",
       Quantity::kLength, "LENGTH"},
      {"--screw-length", &flags->screw_length, "ball-screw length, e.g. 500mm", Quantity::kLength,
       "LENGTH"},
      {"--travel", &flags->travel, "the stage's usable travel, 0: not limited, e.g. 300mm",
       Quantity::kLength, "LENGTH"},
      {"--max-speed", &flags->max_speed, "the motor's speed limit, e.g. 4000rpm", Quantity::kSpeed,
       "SPEED"},
  };
  for (const auto& q : quantities) {
    command->add_option(q.name, *q.value, UnitHelp(q.what, q.quantity))->type_name(q.type);
  }
  command->add_option("--rail-friction", flags->rail_friction,
                      "rail friction coefficient [-], e.g. 0.01");
  command->add_option("--encoder-counts", flags->encoder_counts,
                      "encoder counts per motor revolution [counts/rev], e.g. 6400");
}

void AddOptionFlags(CLI::App* command, PlanOptionFlags* flags) {
  command->add_option("--mode", flags->mode, "planner mode: paper (default) or physical");
  command->add_option("--torque-level", flags->torque_level,
                      "motor curve: peak (default) or rated");
  command->add_flag("--no-friction", flags->no_friction,
                    "plan without Coulomb and viscous friction");
  command->add_option("--nodes", flags->nodes, "samples per cycle, [8, 20000]; 0: 200");
  command
      ->add_option("--dwell", flags->dwell,
                   UnitHelp("vendor dwell after each move, default 1ms", Quantity::kTimeMs))
      ->type_name("TIME");
  command
      ->add_option("--move-done-delay", flags->move_done_delay,
                   UnitHelp("extra delay after each move's Move Done, default 0",
                            Quantity::kTimeMs))
      ->type_name("TIME");
  command
      ->add_option("--ras-delay", flags->ras_delay,
                   UnitHelp("the drive's RAS jerk-limit delay per move, [0, 60] ms; default: "
                            "the axis's, else 3ms, and the band spans 0 to 10ms",
                            Quantity::kTimeMs))
      ->type_name("TIME");
  command
      ->add_option("--move-done-verify", flags->move_done_verify,
                   UnitHelp("the drive's Move Done verify time, [0, 1000] ms; default: the "
                            "axis's, else 10ms, and the band spans 0 to 20ms",
                            Quantity::kTimeMs))
      ->type_name("TIME");
  command
      ->add_option("--in-range-window", flags->in_range_window,
                   "the drive's Move Done In Range window [counts], [1, 100000]; default: the "
                   "axis's, else 10")
      ->type_name("COUNTS");
  command
      ->add_option("--per-move-overhead", flags->per_move_overhead,
                   UnitHelp("replace the modelled per-move overhead (RAS, Move Done, delay) as a "
                            "whole, e.g. with a calibrated value; the band collapses to it",
                            Quantity::kTimeMs))
      ->type_name("TIME");
  command
      ->add_option("--thermal-time-constant", flags->thermal_time_constant,
                   UnitHelp("motor heating time constant of the thermal check, default 600s",
                            Quantity::kDurationS))
      ->type_name("TIME");
  command->add_option("--motor-constant", flags->motor_constant,
                      "motor constant K_m = k_t/sqrt(R) of the energy estimate [N m/sqrt(W)], "
                      "default 0.2");
  command->add_option("--regen-efficiency", flags->regen_efficiency,
                      "share of returned power the supply recovers [-], default 0.8");
  command
      ->add_option("--tracking-limit", flags->tracking_limit,
                   "the axis's following-error limit [counts] a recommendation keeps 80 % "
                   "clear of; default 3200 (the virtual stage's)")
      ->type_name("COUNTS");
}

void AddMotionFlags(CLI::App* command, GoalFlags* goal) {
  command
      ->add_option("--stroke", goal->stroke,
                   UnitHelp("one-way stroke, e.g. 4cm", Quantity::kLength))
      ->type_name("LENGTH");
  command
      ->add_option("--rate", goal->rate, UnitHelp("cycle rate, e.g. 2hz, or max", Quantity::kRate))
      ->type_name("RATE");
  command->add_option("--counts", goal->counts, "vendor distance [counts], one way")
      ->type_name("COUNTS");
  command
      ->add_option("--vel-limit", goal->vel_limit,
                   UnitHelp("vendor velocity limit, e.g. 3000rpm", Quantity::kSpeed))
      ->type_name("SPEED");
  command
      ->add_option("--acc-limit", goal->acc_limit,
                   UnitHelp("vendor acceleration limit, e.g. 299880rpm/s", Quantity::kAcceleration))
      ->type_name("ACCEL");
  command->add_flag("--allow-shorter-stroke", goal->allow_shorter_stroke,
                    "fixed rate: when the motor cannot keep the rate at the stroke, keep the rate "
                    "and give up stroke (the paper's branch) instead of failing with OUT_OF_RANGE");
  command
      ->add_option("--duty", goal->duty,
                   "max rate: 'continuous' (RMS torque within the rated curve indefinitely) or "
                   "a run's length from cold, e.g. 2h [s; s, ms, min, h]")
      ->type_name("DUTY");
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

  PlanFlags plan_flags;
  bool plan_trajectory = false;
  bool plan_details = false;
  CLI::App* plan = app.add_subcommand(
      "plan",
      "plan a motion: --stroke (max rate), --rate (stroke for a rate), both (fixed "
      "rate), or --predict with vendor settings");
  AddStageFlags(plan, &plan_flags.stage);
  AddOptionFlags(plan, &plan_flags.options);
  AddMotionFlags(plan, &plan_flags.goal);
  plan->add_option("--profile", plan_flags.goal.profile,
                   "fixed rate: trapezoidal (default), triangular, quintic, sinusoidal, cycloidal");
  plan->add_option("--ramp-fraction", plan_flags.goal.ramp_fraction,
                   "fixed rate, trapezoidal: (0, 0.25]; default 0.125");
  plan->add_flag(
      "--predict", plan_flags.goal.predict,
      "predict the rate of vendor settings (--counts, --vel-limit, --acc-limit, --dwell)");
  plan->add_flag("--trajectory", plan_trajectory, "print the sampled trajectory (text, CSV)");
  plan->add_flag("--details", plan_details,
                 "text, CSV: after the recommendation, every rate, setting and report of the "
                 "plan (JSON always has them)");

  plan->add_flag("--omit-trajectory", plan_flags.omit_trajectory,
                 "leave the sampled trajectories out of the response");

  ExecuteFlags execute_flags;
  CLI::App* execute = app.add_subcommand(
      "execute",
      "run a motion on an axis: vendor settings (--counts, --vel-limit, --acc-limit) "
      "or a plan (--stroke [--rate max], or --rate HZ); Ctrl-C stops it");
  AddStageFlags(execute, &execute_flags.plan.stage);
  AddOptionFlags(execute, &execute_flags.plan.options);
  AddMotionFlags(execute, &execute_flags.plan.goal);
  execute->add_option("--axis", execute_flags.axis, "axis name (default: the server's first)");
  execute->add_option("--cycles", execute_flags.cycles, "out-and-back repetitions, required");
  execute->add_option("--telemetry-rate", execute_flags.telemetry_rate,
                      UnitHelp("telemetry rate, default the axis's", Quantity::kRate));
  execute->add_option("--idempotency-key", execute_flags.idempotency_key,
                      "a retry with the same key returns the same run");

  SweepFlags sweep_flags;
  CLI::App* sweep = app.add_subcommand(
      "sweep", "rate against stroke over strokes, loads, motors (and profiles at --rate)");
  AddStageFlags(sweep, &sweep_flags.stage);
  AddOptionFlags(sweep, &sweep_flags.options);
  sweep
      ->add_option("--strokes", sweep_flags.strokes,
                   UnitHelp("start:stop:step or a,b,c, e.g. 1.5cm:10cm:0.5cm", Quantity::kLength))
      ->required();
  sweep->add_option("--loads", sweep_flags.loads,
                    UnitHelp("a,b,c or start:stop:step, e.g. 0,40lb,80lb", Quantity::kMass));
  sweep->add_option("--motors", sweep_flags.motors, "comma-separated catalogue motors");
  sweep->add_option("--profiles", sweep_flags.profiles, "comma-separated profiles (with --rate)");
  sweep->add_option("--rate", sweep_flags.rate,
                    UnitHelp("fixed-rate sweep at this cycle rate", Quantity::kRate));
  sweep->add_flag("--execute", sweep_flags.execute, "run each point on the axis");
  sweep->add_option("--cycles", sweep_flags.cycles, "cycles per executed point");
  sweep->add_option("--axis", sweep_flags.axis, "axis for --execute");
  sweep->add_flag("--paper-columns-only", sweep_flags.paper_columns_only,
                  "leave out the time-optimal, feasible-settings, thermal and energy columns "
                  "(faster for large grids)");
  sweep->add_flag("--per-point-events", sweep_flags.per_point_events,
                  "ask for one point per stream message instead of batches (slower; the "
                  "baseline of shuttle-sweep-bench)");
  sweep
      ->add_option("--batch-bytes", sweep_flags.batch_bytes,
                   "bytes of points per stream message, [1024, 1048576]; default 65536")
      ->check(CLI::Range(1024u, 1048576u));

  std::string describe_axis;
  CLI::App* describe = app.add_subcommand("describe", "an axis, its resolved stage and state");
  describe->add_option("--axis", describe_axis, "axis name (default: the first)");

  std::string stop_axis;
  std::string stop_kind;
  bool stop_clear = false;
  CLI::App* stop = app.add_subcommand("stop", "stop an axis, or clear its fault / e-stop latch");
  stop->add_option("--axis", stop_axis, "axis name (default: the first)");
  stop->add_option("--kind", stop_kind, "ramp (default), abrupt or estop (latches)");
  stop->add_flag("--clear", stop_clear, "clear a fault or e-stop latch instead of stopping");

  std::string fleet_file;
  CLI::App* fleet = app.add_subcommand(
      "fleet", "several stages at once, each with its own request (see `fleet run`)");
  fleet->require_subcommand(1);
  CLI::App* fleet_run = fleet->add_subcommand(
      "run",
      "execute every stage of a fleet file concurrently, each its own request (YAML: stages: "
      "target, axis, stroke, rate, cycles, load, dwell, duty, allow_shorter_stroke); progress "
      "per stage, one table, one exit code; a failing stage never stops the others");
  fleet_run->add_option("FILE", fleet_file, "the fleet file (client/cli/README.md)")->required();

  CLI::App* runs = app.add_subcommand("runs", "run records");
  runs->require_subcommand(1);
  v1::ListRunsRequest list_request;
  int list_limit = 0;
  std::string list_state;
  CLI::App* runs_list = runs->add_subcommand("list", "runs, newest first");
  runs_list->add_option("--limit", list_limit, "at most this many (0: 50)");
  runs_list->add_option("--state", list_state,
                        absl::StrCat("one of ", wire::EnumLabels(v1::RunState_descriptor())));
  std::string run_id;
  bool run_telemetry = false;
  CLI::App* runs_get = runs->add_subcommand("get", "one run; --telemetry for its samples");
  runs_get->add_option("ID", run_id, "run id")->required();
  runs_get->add_flag("--telemetry", run_telemetry, "print the run's telemetry samples");

  CalibrateFlags calibrate_flags;
  CLI::App* calibrate = app.add_subcommand(
      "calibrate",
      "fit the drive's per-move overhead to a rate you measured with vendor settings (--counts, "
      "--vel-limit, --acc-limit, --dwell, --measured-rate) and re-predict the other strokes");
  AddStageFlags(calibrate, &calibrate_flags.stage);
  AddOptionFlags(calibrate, &calibrate_flags.options);
  AddMotionFlags(calibrate, &calibrate_flags.goal);
  calibrate
      ->add_option("--measured-rate", calibrate_flags.measured_rate,
                   UnitHelp("the cycle rate measured with those settings", Quantity::kRate))
      ->type_name("RATE");
  calibrate
      ->add_option("--strokes", calibrate_flags.strokes,
                   UnitHelp("re-predict these strokes (a,b,c or start:stop:step); default the "
                            "reference strokes",
                            Quantity::kLength));
  calibrate->add_option("--axis", calibrate_flags.axis,
                        "the axis the settings ran on (its stage and drive timing)");
  calibrate->add_flag("--save", calibrate_flags.save,
                      "save it for --axis (role operate): later executions predict with it");
  std::string calibrations_axis;
  CLI::App* calibrations =
      app.add_subcommand("calibrations", "the saved calibrations, newest first");
  calibrations->add_option("--axis", calibrations_axis, "only this axis");

  v1::IdentifyRequest identify_request;
  std::string identify_run;
  int identify_half_window = 0;
  double identify_min_speed_fraction = 0.0;  // sent only when given
  CLI::App* identify = app.add_subcommand(
      "identify",
      "fit inertia, viscous and Coulomb friction to a run's telemetry, and compare the rate "
      "predicted with them and with the configured model against the measured");
  identify->add_option("RUN_ID", identify_run, "run id (see `shuttlectl runs list`)")->required();
  identify->add_option("--half-window", identify_half_window,
                       "smoothing half window [samples], [2, 1000]; 0: 2");
  double identify_outlier_sigma = 0.0;  // sent only when given
  identify->add_option("--outlier-sigma", identify_outlier_sigma,
                       "drop residuals past this many RMS and refit, 0 or [1, 100]; default 0 "
                       "(no trimming)");
  identify->add_option("--min-speed-fraction", identify_min_speed_fraction,
                       "leave out samples slower than this share of the peak speed, [0, 1); "
                       "default 0.05");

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
  std::vector<FleetStage> fleet_stages;
  absl::StatusOr<std::vector<std::string>> targets;
  if (fleet_run->parsed()) {
    if (app.count("--target") > 0 || !global.targets.empty() || !global.fleet.empty()) {
      return usage(absl::InvalidArgumentError(
          "fleet run takes its targets from FILE: no --target, --targets or --fleet"));
    }
    absl::StatusOr<std::string> text = ReadFile("fleet run", fleet_file);
    if (!text.ok()) return usage(text.status());
    absl::StatusOr<std::vector<FleetStage>> stages = ParseFleetStages(*text);
    if (!stages.ok()) {
      return usage(absl::InvalidArgumentError(
          absl::StrCat("'", fleet_file, "': ", stages.status().message())));
    }
    fleet_stages = *std::move(stages);
    targets.emplace();
    for (const FleetStage& stage : fleet_stages) targets->push_back(stage.target);
  } else {
    targets =
        ResolveTargets(global.target, app.count("--target") > 0, global.targets, global.fleet);
  }
  if (!targets.ok()) return usage(targets.status());
  const bool streaming = execute->parsed() || sweep->parsed() || fleet_run->parsed();
  absl::StatusOr<CallOptions> options = BuildCallOptions(global, streaming, env.cancel);
  if (!options.ok()) return usage(options.status());
  const OutputFormat format =
      global.json ? OutputFormat::kJson : (global.csv ? OutputFormat::kCsv : OutputFormat::kText);
  // A sweep of one target streams its rows to stdout as they come: no bar
  // on the same terminal to cross them.
  const bool rows_on_terminal = sweep->parsed() && targets->size() == 1 && env.stdout_is_terminal;
  Progress progress(&err, env.stderr_is_terminal && !global.no_progress && !rows_on_terminal,
                    targets->size(),
                    execute->parsed() || fleet_run->parsed() ? "cycles" : "points");
  const auto label = [&](size_t slot) {
    if (!fleet_stages.empty()) return absl::StrCat(fleet_stages[slot].name, ": ");
    return targets->size() > 1 ? absl::StrCat((*targets)[slot], ": ") : std::string();
  };

  TargetCall call;
  std::optional<SweepRowWriter> sweep_rows;
  if (plan->parsed()) {
    plan_flags.omit_trajectory =
        plan_flags.omit_trajectory || (format != OutputFormat::kJson && !plan_trajectory);
    absl::StatusOr<v1::PlanRequest> request = BuildPlanRequest(plan_flags);
    if (!request.ok()) return usage(request.status());
    call = [&, request = *request](v1::Motion::StubInterface* stub, size_t) {
      return RunPlan(stub, request, plan_trajectory, *options, plan_details);
    };
  } else if (execute->parsed()) {
    absl::StatusOr<v1::ExecuteRequest> request = BuildExecuteRequest(execute_flags);
    if (!request.ok()) return usage(request.status());
    call = [&, request = *request](v1::Motion::StubInterface* stub, size_t slot) {
      return RunExecute(stub, request, *options, {&progress, slot, label(slot)},
                        env.execute_options);
    };
  } else if (sweep->parsed()) {
    absl::StatusOr<v1::SweepRequest> request = BuildSweepRequest(sweep_flags);
    if (!request.ok()) return usage(request.status());
    // One target: rows go out as they arrive. Several: they are held, to
    // be merged into one table with a target column.
    if (targets->size() == 1) {
      sweep_rows.emplace(format, SweepColumnsFor(*request), &out);
    }
    call = [&, request = *request](v1::Motion::StubInterface* stub, size_t slot) {
      return RunSweep(stub, request, *options, {&progress, slot, label(slot)},
                      sweep_rows.has_value() ? &*sweep_rows : nullptr);
    };
  } else if (fleet_run->parsed()) {
    std::vector<v1::ExecuteRequest> requests;
    for (size_t i = 0; i < fleet_stages.size(); ++i) {
      absl::StatusOr<v1::ExecuteRequest> request = BuildExecuteRequest(fleet_stages[i].flags);
      if (!request.ok()) {
        return usage(absl::InvalidArgumentError(absl::StrCat(fleet_file, ": stages[", i, "] (",
                                                             fleet_stages[i].name,
                                                             "): ", request.status().message())));
      }
      requests.push_back(*std::move(request));
    }
    call = [&, requests](v1::Motion::StubInterface* stub, size_t slot) {
      return RunExecute(stub, requests[slot], *options, {&progress, slot, label(slot)},
                        env.execute_options);
    };
  } else if (describe->parsed()) {
    v1::DescribeStageRequest request;
    request.set_axis(describe_axis);
    call = [&, request](v1::Motion::StubInterface* stub, size_t) {
      return RunDescribe(stub, request, *options);
    };
  } else if (stop->parsed()) {
    absl::StatusOr<v1::StopRequest> request = BuildStopRequest(stop_axis, stop_kind, stop_clear);
    if (!request.ok()) return usage(request.status());
    call = [&, request = *request](v1::Motion::StubInterface* stub, size_t) {
      return RunStop(stub, request, *options);
    };
  } else if (runs_list->parsed()) {
    list_request.set_limit(list_limit);
    if (!list_state.empty()) {
      const google::protobuf::EnumValueDescriptor* state =
          wire::EnumValueOfLabel(v1::RunState_descriptor(), list_state);
      if (state == nullptr || state->number() == 0) {
        return usage(absl::InvalidArgumentError(
            absl::StrCat("--state '", list_state, "': not a run state; one of ",
                         wire::EnumLabels(v1::RunState_descriptor()))));
      }
      list_request.set_state(static_cast<v1::RunState>(state->number()));
    }
    call = [&](v1::Motion::StubInterface* stub, size_t) {
      return RunListRuns(stub, list_request, *options);
    };
  } else if (runs_get->parsed()) {
    v1::GetRunRequest request;
    request.set_run_id(run_id);
    request.set_include_telemetry(run_telemetry);
    call = [&, request](v1::Motion::StubInterface* stub, size_t) {
      return RunGetRun(stub, request, *options);
    };
  } else if (calibrate->parsed()) {
    absl::StatusOr<v1::CalibrateRequest> request = BuildCalibrateRequest(calibrate_flags);
    if (!request.ok()) return usage(request.status());
    call = [&, request = *request](v1::Motion::StubInterface* stub, size_t) {
      return RunCalibrate(stub, request, *options);
    };
  } else if (calibrations->parsed()) {
    v1::ListCalibrationsRequest request;
    request.set_axis(calibrations_axis);
    call = [&, request](v1::Motion::StubInterface* stub, size_t) {
      return RunListCalibrations(stub, request, *options);
    };
  } else if (identify->parsed()) {
    identify_request.set_run_id(identify_run);
    identify_request.set_half_window(identify_half_window);
    if (identify->count("--min-speed-fraction") > 0) {
      identify_request.set_min_speed_fraction(identify_min_speed_fraction);
    }
    if (identify->count("--outlier-sigma") > 0) {
      identify_request.set_outlier_sigma(identify_outlier_sigma);
    }
    call = [&](v1::Motion::StubInterface* stub, size_t) {
      return RunIdentify(stub, identify_request, *options);
    };
  } else {
    err << "shuttlectl: no command given\n" << app.help();
    return kExitUsage;
  }

  absl::StatusOr<StubFactory> factory = BuildStubFactory(global, env.stub_factory);
  if (!factory.ok()) return usage(factory.status());
  std::vector<TargetResult> results = FanOut(*targets, *factory, call);
  progress.Finish();
  // A fleet's stages by name (two stages may share a server).
  for (size_t i = 0; i < fleet_stages.size(); ++i) {
    if (fleet_stages[i].name != fleet_stages[i].target) {
      results[i].target = absl::StrCat(fleet_stages[i].name, "@", fleet_stages[i].target);
    }
  }
  return WriteResults(results, format, out, err);
}

}  // namespace shuttle::cli
