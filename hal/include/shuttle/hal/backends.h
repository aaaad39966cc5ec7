// The drive backends this build has: one line each in hal/src/backends.cc.
// Adding a backend is its folder under hal/, its line there and its
// library in hal/CMakeLists.txt; the server finds it by name.
#pragma once

#include <string>
#include <vector>

#include "shuttle/hal/backend.h"

namespace shuttle::hal {

// Every backend, in a fixed order (the first is the default of an axis
// whose config names none).
const std::vector<Backend>& Backends();

// The backend of `name`, or null.
const Backend* FindBackend(const std::string& name);

// "virtual, clearpath": the names, for messages.
std::string BackendNames();

}  // namespace shuttle::hal
