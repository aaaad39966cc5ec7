// Reading a motor file: the one place a motor curve comes from disk.
#include "motor_files.h"

#include <fstream>
#include <sstream>

#include "absl/strings/str_cat.h"
#include "absl/strings/string_view.h"
#include "absl/strings/strip.h"
#include "shuttle/planner/motor_catalog.h"

namespace shuttle::server {

absl::StatusOr<planner::MotorModel> LoadMotorFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) return absl::NotFoundError(absl::StrCat("motor file '", path, "' cannot be read"));
  std::stringstream text;
  text << in.rdbuf();
  absl::string_view name = path;
  if (const size_t slash = name.rfind('/'); slash != absl::string_view::npos) {
    name.remove_prefix(slash + 1);
  }
  absl::ConsumeSuffix(&name, ".csv");
  return planner::ParseMotorCsv(name, text.str());
}

}  // namespace shuttle::server
