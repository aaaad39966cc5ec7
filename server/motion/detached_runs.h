// Runs the server owns: a detached Execute's motion, on a thread of its
// own, with no client. The host watchdog stays fed by its telemetry loop,
// its stop conditions are checked as any run's, a Stop on its axis stops
// it, and the server's shutdown stops it and waits for it.
#pragma once

#include <atomic>
#include <list>
#include <memory>
#include <mutex>
#include <thread>

#include "absl/status/statusor.h"
#include "shuttle/server/motion/execution.h"

namespace shuttle::server {

struct ServiceContext;

class DetachedRuns {
 public:
  DetachedRuns() = default;
  ~DetachedRuns();  // stops none: JoinAll first (the shutdown stops the axes)
  DetachedRuns(const DetachedRuns&) = delete;
  DetachedRuns& operator=(const DetachedRuns&) = delete;

  // Starts `request` (its telemetry is not streamed) and returns once it is
  // accepted (or replayed): its accepted event; or the refusal, with nothing
  // moved, as RunExecution gives it.
  absl::StatusOr<AcceptedMotion> Start(ServiceContext& context, ExecutionRequest request);
  // Waits for every run to end (after the shutdown has stopped them).
  void JoinAll();

 private:
  struct Run {
    std::thread thread;
    std::atomic<int> stop_cause{0};
    std::atomic<bool> done{false};
  };
  void ReapDone();  // joins the runs that ended (mutex_ held)

  std::mutex mutex_;
  std::list<std::unique_ptr<Run>> runs_;
};

}  // namespace shuttle::server
