// The verbs of shuttlectl, one file each in this folder, and the per-target
// runners other code (the tests, fleet run) calls directly.
#pragma once

#include <functional>
#include <memory>
#include <vector>

#include "cli/sweep_writer.h"
#include "cli/target_result.h"
#include "cli/verb.h"
#include "shuttle/v1/motion.grpc.pb.h"

namespace shuttle::cli {

// Every verb, in the order `shuttlectl --help` lists them.
std::vector<std::unique_ptr<Verb>> AllVerbs();

std::unique_ptr<Verb> MakePlanVerb();
std::unique_ptr<Verb> MakeExecuteVerb();
std::unique_ptr<Verb> MakeSweepVerb();
std::unique_ptr<Verb> MakeDescribeVerb();
std::unique_ptr<Verb> MakeStopVerb();
std::unique_ptr<Verb> MakeFleetRunVerb();
std::unique_ptr<Verb> MakeRunsVerb();
std::unique_ptr<Verb> MakeCalibrateVerb();
std::unique_ptr<Verb> MakeCalibrationsVerb();
std::unique_ptr<Verb> MakeIdentifyVerb();

struct ExecuteOptions {
  // After Ctrl-C, how long to poll GetRun for the run's summary [s].
  double summary_wait_s = 10.0;
  // Sees every event as it arrives (before RunExecute handles it); may be empty.
  std::function<void(const v1::ExecuteEvent&)> on_event;
};

// execute (and fleet run): streams the run; the result is its
// ExecuteSummary. After Ctrl-C the summary is fetched with GetRun (the
// server stops the axis first).
TargetResult RunExecute(v1::Motion::StubInterface* stub, const v1::ExecuteRequest& request,
                        const CallOptions& options, const TargetOutput& output,
                        const ExecuteOptions& execute_options = {});

// sweep: one row per point, in index order; the points received before a
// failure are kept. With `rows`, each point is written there as it arrives
// and the result holds none (`streamed`); otherwise the result holds them all.
TargetResult RunSweep(v1::Motion::StubInterface* stub, const v1::SweepRequest& request,
                      const CallOptions& options, const TargetOutput& output,
                      SweepRowWriter* rows = nullptr);

// describe: the axis's stage, state and drive timing.
TargetResult RunDescribe(v1::Motion::StubInterface* stub, const v1::DescribeStageRequest& request,
                         const CallOptions& options, const TargetOutput& output = {});

}  // namespace shuttle::cli
