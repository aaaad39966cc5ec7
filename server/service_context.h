// What every RPC handler shares: the catalogue, the axes, the run records.
#pragma once

#include <atomic>
#include <memory>
#include <string>
#include <vector>

#include "auth.h"
#include "axis_registry.h"
#include "catalog.h"
#include "run_store.h"

namespace shuttle::server {

struct ServiceContext {
  Catalog catalog;
  AxisRegistry axes;
  std::unique_ptr<RunStore> runs;
  Authorizer authorizer{AuthConfig{}};
  std::atomic<bool> shutting_down{false};  // set first on SIGTERM: motions stop
};

// The stage name plans use when a request names none: the first axis's.
inline std::string DefaultStageName(const ServiceContext& context) {
  const std::vector<AxisEntry*> axes = context.axes.All();
  return axes.empty() ? std::string("reference") : axes.front()->stage.name;
}

}  // namespace shuttle::server
