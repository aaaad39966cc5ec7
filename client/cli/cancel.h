// Cancellation of in-flight calls: a registry of live ClientContexts that
// Ctrl-C cancels all at once (the server then ramps its axis to a stop).
#pragma once

#include <grpcpp/client_context.h>

#include <atomic>
#include <mutex>
#include <set>

namespace shuttle::cli {

class CancelRegistry {
 public:
  // Registers `context` for the lifetime of the scope; a context registered
  // after CancelAll() is cancelled at once.
  class Scope {
   public:
    Scope(CancelRegistry* registry, grpc::ClientContext* context);
    ~Scope();
    Scope(const Scope&) = delete;
    Scope& operator=(const Scope&) = delete;

   private:
    CancelRegistry* registry_;
    grpc::ClientContext* context_;
  };

  // Cancels every registered context and every one registered from now on.
  void CancelAll();
  // True once CancelAll() was called.
  bool cancelled() const { return cancelled_.load(); }

 private:
  void Add(grpc::ClientContext* context);
  void Remove(grpc::ClientContext* context);

  std::mutex mutex_;
  std::set<grpc::ClientContext*> contexts_;  // guarded by mutex_
  std::atomic<bool> cancelled_{false};
};

// Blocks SIGINT and SIGTERM in the calling thread (call it first in main,
// before any other thread exists, so every thread inherits the mask) and
// starts a thread that waits for them: the first cancels `registry`, a
// second one exits the process with kExitInterrupted at once.
void InstallInterruptHandler(CancelRegistry* registry);

}  // namespace shuttle::cli
