// Options shared by the planners: which method, which torque curve, friction.
#pragma once

#include "absl/status/status.h"
#include "absl/strings/string_view.h"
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

// The one check of a node count (samples per cycle): in [kMinNodes,
// kMaxNodes], and a multiple of 4 where the paper's method steps it a
// quarter period at a time (`paper_steps`). The message names `field`.
absl::Status ValidateNodes(int nodes, bool paper_steps, absl::string_view field = "nodes");

struct PlannerOptions {
  PlannerMode mode = PlannerMode::kPaper;
  EnvelopeOptions envelope;  // which torque curve, and friction: the shared envelope options
  int nodes = 200;  // samples per cycle, in [kMinNodes, kMaxNodes]; a multiple of 4 in paper mode

  absl::Status Validate() const;
};

const char* PlannerModeName(PlannerMode mode);

}  // namespace shuttle::planner
