// The axes a server drives, each with one owner at a time: a second motion
// on a busy axis is refused (ABORTED), never queued behind it.
#pragma once

#include <atomic>
#include <map>
#include <memory>
#include <optional>
#include <utility>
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

// Every axis's Stop count (hal::Axis::stop_count) at one instant, a
// request's arrival: the motion it asks for is refused, without moving, if
// its axis has been stopped since.
class StopSnapshot {
 public:
  // The count `axis` had then; nullopt for an axis not taken (no check).
  std::optional<uint64_t> For(const AxisEntry& axis) const {
    for (const auto& [entry, count] : counts_) {
      if (entry == &axis) return count;
    }
    return std::nullopt;
  }

 private:
  friend class AxisRegistry;
  std::vector<std::pair<const AxisEntry*, uint64_t>> counts_;
};

class AxisRegistry {
 public:
  void Add(std::unique_ptr<AxisEntry> entry);
  // The named axis ("" = the first); NOT_FOUND names the known ones.
  absl::StatusOr<AxisEntry*> Find(const std::string& name) const;
  // Takes the axis for a motion, or ABORTED if another motion holds it.
  absl::StatusOr<AxisLease> Acquire(const std::string& name) const;
  std::vector<std::string> Names() const;
  // The Stop count of every axis, now.
  StopSnapshot Stops() const;
  std::vector<AxisEntry*> All() const;

 private:
  std::vector<std::unique_ptr<AxisEntry>> entries_;
};

}  // namespace shuttle::server
