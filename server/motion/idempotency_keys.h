// One request at a time per idempotency key, from its arrival until its run
// record exists: a concurrent retry then finds the record and replays it,
// rather than racing the first for the axis (and being told it is busy).
#pragma once

#include <condition_variable>
#include <map>
#include <mutex>
#include <string>

namespace shuttle::server {

class IdempotencyKeys {
 public:
  // A held key; released by Release() or when destroyed.
  class Hold {
   public:
    Hold() = default;
    Hold(IdempotencyKeys* keys, std::string key) : keys_(keys), key_(std::move(key)) {}
    Hold(Hold&& other) noexcept : keys_(other.keys_), key_(std::move(other.key_)) {
      other.keys_ = nullptr;
    }
    Hold& operator=(Hold&&) = delete;
    Hold(const Hold&) = delete;
    ~Hold() { Release(); }
    void Release() {
      if (keys_ != nullptr) keys_->Give(key_);
      keys_ = nullptr;
    }

   private:
    IdempotencyKeys* keys_ = nullptr;
    std::string key_;
  };

  // Waits until no other request holds `key`, then holds it. An empty key
  // holds nothing.
  Hold Take(const std::string& key) {
    if (key.empty()) return Hold();
    std::unique_lock<std::mutex> lock(mu_);
    freed_.wait(lock, [&] { return held_.count(key) == 0; });
    held_.emplace(key, true);
    return Hold(this, key);
  }

 private:
  void Give(const std::string& key) {
    {
      std::lock_guard<std::mutex> lock(mu_);
      held_.erase(key);
    }
    freed_.notify_all();
  }

  std::mutex mu_;
  std::condition_variable freed_;
  std::map<std::string, bool> held_;
};

}  // namespace shuttle::server
