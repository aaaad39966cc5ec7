// How the HAL backends' configs refuse a field: one field error (base::
// FieldError) whose path is the config key under its section, e.g.
// "clearpath.port_index", for the virtual stage's and the ClearPath drive's
// checks alike.
#pragma once

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/string_view.h"
#include "shuttle/base/field_error.h"

namespace shuttle::hal {

class ConfigFields {
 public:
  // `section` is the config's key in an axis entry: "clearpath" or "virtual".
  explicit constexpr ConfigFields(absl::string_view section) : section_(section) {}

  template <typename T>
  absl::Status Bad(absl::string_view field, const T& value, absl::string_view rule) const {
    return base::InvalidField(absl::StrCat(section_, ".", field), value, rule);
  }

 private:
  absl::string_view section_;
};

}  // namespace shuttle::hal
