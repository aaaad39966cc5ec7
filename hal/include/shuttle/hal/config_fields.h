// How the HAL backends' configs refuse a field: one INVALID_ARGUMENT shape,
// "<config>: <field> = <value>: <rule>", for the virtual stage's and the
// ClearPath drive's checks alike.
#pragma once

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/string_view.h"

namespace shuttle::hal {

class ConfigFields {
 public:
  // `config` names the config in every message, e.g. "clearpath config".
  explicit constexpr ConfigFields(absl::string_view config) : config_(config) {}

  template <typename T>
  absl::Status Bad(absl::string_view field, const T& value, absl::string_view rule) const {
    return absl::InvalidArgumentError(absl::StrCat(config_, ": ", field, " = ", value, ": ", rule));
  }

 private:
  absl::string_view config_;
};

}  // namespace shuttle::hal
