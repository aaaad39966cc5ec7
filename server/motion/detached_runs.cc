// Server-owned runs.
#include "shuttle/server/motion/detached_runs.h"

#include <condition_variable>
#include <optional>
#include <utility>

#include "shuttle/server/service_context.h"
#include "spdlog/spdlog.h"

namespace shuttle::server {
namespace {

// Hands the accepted event (or the refusal) to the caller waiting in Start;
// every later event is the record's alone (a detached run has no stream).
class Handoff {
 public:
  void Set(absl::StatusOr<AcceptedMotion> outcome) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!outcome_.has_value()) outcome_ = std::move(outcome);
    cv_.notify_all();
  }
  absl::StatusOr<AcceptedMotion> Wait() {
    std::unique_lock<std::mutex> lock(mutex_);
    cv_.wait(lock, [this] { return outcome_.has_value(); });
    return *outcome_;
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  std::optional<absl::StatusOr<AcceptedMotion>> outcome_;
};

class HandoffSink final : public EventSink {
 public:
  explicit HandoffSink(std::shared_ptr<Handoff> handoff) : handoff_(std::move(handoff)) {}
  bool Send(ExecutionEvent event) override {
    if (auto* accepted = std::get_if<AcceptedMotion>(&event)) handoff_->Set(*accepted);
    return true;  // no client to lose: the motion goes on
  }
  bool TrySend(ExecutionEvent, bool& dropped) override {
    dropped = false;
    return true;
  }

 private:
  std::shared_ptr<Handoff> handoff_;
};

}  // namespace

DetachedRuns::~DetachedRuns() { JoinAll(); }

void DetachedRuns::ReapDone() {
  for (auto it = runs_.begin(); it != runs_.end();) {
    if ((*it)->done.load()) {
      (*it)->thread.join();
      it = runs_.erase(it);
    } else {
      ++it;
    }
  }
}

absl::StatusOr<AcceptedMotion> DetachedRuns::Start(ServiceContext& context,
                                                   ExecutionRequest request) {
  request.stream_telemetry = false;
  auto handoff = std::make_shared<Handoff>();
  auto run = std::make_unique<Run>();
  Run* owned = run.get();
  owned->thread = std::thread([&context, request = std::move(request), handoff, owned] {
    HandoffSink sink(handoff);
    const absl::StatusOr<ExecutionSummary> summary =
        RunExecution(context, request, sink, owned->stop_cause);
    if (!summary.ok()) {
      handoff->Set(summary.status());
    } else {
      // Accepted was sent before the motion ended; this only guards a caller
      // from waiting forever should it not have been.
      handoff->Set(absl::InternalError("the run ended without being accepted"));
      spdlog::info("detached run {} ended: {} after {} of {} cycles", summary->run_id,
                   StopReasonLabel(summary->stop_reason), summary->completed_cycles,
                   summary->requested_cycles);
    }
    owned->done.store(true);
  });
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ReapDone();
    runs_.push_back(std::move(run));
  }
  return handoff->Wait();
}

void DetachedRuns::JoinAll() {
  std::list<std::unique_ptr<Run>> runs;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    runs.swap(runs_);
  }
  for (auto& run : runs) {
    if (run->thread.joinable()) run->thread.join();
  }
}

}  // namespace shuttle::server
