// The axes a server drives, each with one owner at a time: a second motion
// on a busy axis is refused (ABORTED), never queued behind it.
#pragma once

#include <atomic>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "shuttle/hal/axis.h"
#include "shuttle/planner/stage.h"

namespace shuttle::server {

struct AxisEntry {
  std::string name;
  std::string backend;            // virtual | clearpath
  planner::StageModel stage;      // the stage model the axis is configured with
  double default_telemetry_hz = 0.0;  // [Hz]
  std::unique_ptr<hal::Axis> axis;
  std::atomic<bool> owned{false};  // a motion (Execute or executed Sweep point) holds it
  // Operator Stops (the Stop RPC) so far: a motion that sees it change was
  // stopped by an operator.
  std::atomic<int64_t> operator_stops{0};
};

// Holds an axis for one motion; releases it when destroyed.
class AxisLease {
 public:
  explicit AxisLease(AxisEntry* entry) : entry_(entry) {}
  ~AxisLease() {
    if (entry_ != nullptr) entry_->owned.store(false);
  }
  AxisLease(AxisLease&& other) noexcept : entry_(other.entry_) { other.entry_ = nullptr; }
  AxisLease(const AxisLease&) = delete;
  AxisEntry* operator->() const { return entry_; }
  AxisEntry& operator*() const { return *entry_; }

 private:
  AxisEntry* entry_;
};

class AxisRegistry {
 public:
  void Add(std::unique_ptr<AxisEntry> entry);
  // The named axis ("" = the first); NOT_FOUND names the known ones.
  absl::StatusOr<AxisEntry*> Find(const std::string& name) const;
  // Takes the axis for a motion, or ABORTED if another motion holds it.
  absl::StatusOr<AxisLease> Acquire(const std::string& name) const;
  std::vector<std::string> Names() const;
  std::vector<AxisEntry*> All() const;

 private:
  std::vector<std::unique_ptr<AxisEntry>> entries_;
};

}  // namespace shuttle::server
