// A server-streaming reactor whose messages come from a worker thread: the
// one place where the callback API's self-owned reactor lives and dies.
//
// The worker calls Send() for each message (it blocks while too many are
// queued: bounded memory however long the stream) and returns the final
// status. Client cancellation or a passed deadline sets stop_cause(), and
// Send() then returns false, so the worker can stop its motion and finish.
#pragma once

#include <atomic>
#include <condition_variable>
#include <deque>
#include <functional>
#include <mutex>
#include <optional>
#include <thread>

#include "execution.h"
#include "grpcpp/grpcpp.h"

namespace shuttle::server {

template <typename Message>
class StreamingReactor final : public grpc::ServerWriteReactor<Message> {
 public:
  using Work = std::function<grpc::Status(StreamingReactor&)>;
  static constexpr size_t kMaxQueued = 64;

  // Starts `work` on its own thread. The reactor deletes itself in OnDone.
  static StreamingReactor* Start(grpc::CallbackServerContext* context, Work work) {
    auto* reactor = new StreamingReactor(context);
    // The worker waits for mu_ until worker_ is assigned: OnDone joins it.
    std::lock_guard<std::mutex> lock(reactor->mu_);
    reactor->worker_ = std::thread([reactor, work = std::move(work)] {
      { std::lock_guard<std::mutex> started(reactor->mu_); }
      const grpc::Status status = work(*reactor);
      reactor->FinishWhenDrained(status);
    });
    return reactor;
  }

  // Queues a message; false once the stream is cancelled or broken.
  bool Send(Message message) {
    std::unique_lock<std::mutex> lock(mu_);
    cv_.wait(lock, [&] { return queue_.size() < kMaxQueued || broken_; });
    if (broken_) return false;
    queue_.push_back(std::move(message));
    StartNextWrite();
    return true;
  }

  const std::atomic<int>& stop_cause() const { return stop_cause_; }

  void OnWriteDone(bool ok) override {
    std::lock_guard<std::mutex> lock(mu_);
    writing_ = false;
    if (!ok) {
      broken_ = true;
      queue_.clear();
      if (stop_cause_.load() == 0) stop_cause_.store(static_cast<int>(StopCause::kCancelled));
    } else {
      queue_.pop_front();
    }
    cv_.notify_all();
    StartNextWrite();
  }

  void OnCancel() override {
    const bool deadline = context_->deadline() <= std::chrono::system_clock::now();
    stop_cause_.store(static_cast<int>(deadline ? StopCause::kDeadline : StopCause::kCancelled));
    std::lock_guard<std::mutex> lock(mu_);
    broken_ = true;
    cv_.notify_all();
  }

  void OnDone() override {
    if (worker_.joinable()) worker_.join();
    delete this;
  }

 private:
  explicit StreamingReactor(grpc::CallbackServerContext* context) : context_(context) {}

  void FinishWhenDrained(const grpc::Status& status) {
    std::lock_guard<std::mutex> lock(mu_);
    final_status_ = status;
    StartNextWrite();
  }

  // Starts the next write, or finishes once the queue is empty. Holds mu_.
  void StartNextWrite() {
    if (writing_ || finished_) return;
    if (!queue_.empty() && !broken_) {
      writing_ = true;
      this->StartWrite(&queue_.front());
      return;
    }
    if (final_status_.has_value()) {
      finished_ = true;
      this->Finish(*final_status_);
    }
  }

  grpc::CallbackServerContext* context_;
  std::mutex mu_;
  std::condition_variable cv_;
  std::deque<Message> queue_;
  bool writing_ = false;
  bool broken_ = false;
  bool finished_ = false;
  std::optional<grpc::Status> final_status_;
  std::atomic<int> stop_cause_{0};
  std::thread worker_;
};

}  // namespace shuttle::server
