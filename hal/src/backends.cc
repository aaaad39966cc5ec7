// The list of drive backends: one line per backend.
#include "shuttle/hal/backends.h"

#include "absl/strings/str_join.h"
#include "shuttle/hal/clearpath/clearpath_backend.h"
#include "shuttle/hal/virtual/virtual_backend.h"

namespace shuttle::hal {

const std::vector<Backend>& Backends() {
  static const std::vector<Backend>* const all = new std::vector<Backend>{
      virtual_stage::Backend(),  // the default
      clearpath::Backend(),
  };
  return *all;
}

const Backend* FindBackend(const std::string& name) {
  for (const Backend& backend : Backends()) {
    if (backend.name == name) return &backend;
  }
  return nullptr;
}

std::string BackendNames() {
  std::vector<std::string> names;
  for (const Backend& backend : Backends()) names.push_back(backend.name);
  return absl::StrJoin(names, ", ");
}

}  // namespace shuttle::hal
