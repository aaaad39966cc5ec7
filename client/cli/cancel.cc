// The cancel registry and the signal-waiting thread.
#include "cli/cancel.h"

#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <cstring>
#include <mutex>
#include <thread>

#include "cli/exit_codes.h"

namespace shuttle::cli {

CancelRegistry::Scope::Scope(CancelRegistry* registry, grpc::ClientContext* context)
    : registry_(registry), context_(context) {
  if (registry_ != nullptr) registry_->Add(context_);
}

CancelRegistry::Scope::~Scope() {
  if (registry_ != nullptr) registry_->Remove(context_);
}

void CancelRegistry::CancelAll() {
  std::lock_guard<std::mutex> lock(mutex_);
  cancelled_.store(true);
  for (grpc::ClientContext* context : contexts_) context->TryCancel();
}

void CancelRegistry::Add(grpc::ClientContext* context) {
  std::lock_guard<std::mutex> lock(mutex_);
  contexts_.insert(context);
  if (cancelled_.load()) context->TryCancel();
}

void CancelRegistry::Remove(grpc::ClientContext* context) {
  std::lock_guard<std::mutex> lock(mutex_);
  contexts_.erase(context);
}

void InstallInterruptHandler(CancelRegistry* registry) {
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);
  std::thread([registry, signals] {
    int interrupts = 0;
    while (true) {
      int signal_number = 0;
      if (sigwait(&signals, &signal_number) != 0) continue;
      if (++interrupts > 1) _exit(kExitInterrupted);
      constexpr char kMessage[] =
          "\nshuttlectl: interrupted, cancelling (the server stops the axis); again to quit\n";
      [[maybe_unused]] const ssize_t written = write(STDERR_FILENO, kMessage, sizeof(kMessage) - 1);
      registry->CancelAll();
    }
  }).detach();
}

}  // namespace shuttle::cli
