// Options shared by the planners: which method, which torque curve, friction.
#pragma once

#include "absl/status/status.h"
#include "shuttle/planner/envelope.h"

namespace shuttle::planner {

enum class PlannerMode {
  // The published method: N nodes per cycle, its semi-implicit time stepping
  // and its symmetric torque bound, so its numbers can be reproduced.
  kPaper,
  // Exact closed-form integration; braking bounded by the braking envelope.
  kPhysical,
};

// Bounds on user-controlled sizes, so no request can ask for unbounded work.
// At kMaxNodes a fixed-rate Plan with its sampled trajectory answers in
// about 3.4 MB (inside a client's default 4 MB) and costs about a quarter
// of a second (the README's "Limits").
inline constexpr int kMinNodes = 8;
inline constexpr int kMaxNodes = 20000;

struct PlannerOptions {
  PlannerMode mode = PlannerMode::kPaper;
  TorqueLevel torque_level = TorqueLevel::kPeak;
  bool friction = true;
  int nodes = 200;  // samples per cycle, in [kMinNodes, kMaxNodes]; a multiple of 4 in paper mode

  EnvelopeOptions envelope() const { return {torque_level, friction}; }
  absl::Status Validate() const;
};

const char* PlannerModeName(PlannerMode mode);

}  // namespace shuttle::planner
