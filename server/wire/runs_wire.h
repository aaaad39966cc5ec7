// ListRuns' request into the run store's query (its filters validated) and
// the text its page tokens are bound to (page_token.h).
#pragma once

#include <string>

#include "absl/status/statusor.h"
#include "shuttle/server/records/run_store.h"
#include "shuttle/v1/runs.pb.h"

namespace shuttle::server {

struct ListRunsCall {
  RunQuery query;
  std::string filters;  // what a page token of this listing must carry
};

// INVALID_ARGUMENT naming the field for a page size past 1000, an unknown
// state, a timestamp out of range, or a page token of other filters.
absl::StatusOr<ListRunsCall> ListRunsCallFromWire(const v1::ListRunsRequest& request);

}  // namespace shuttle::server
