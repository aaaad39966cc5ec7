// Reading a motor file: the one place a motor curve comes from disk.
#include "shuttle/server/config/motor_files.h"

#include "absl/strings/str_cat.h"
#include "absl/strings/string_view.h"
#include "absl/strings/strip.h"
#include "shuttle/base/bounded_file.h"
#include "shuttle/planner/motor_catalog.h"

namespace shuttle::server {

absl::StatusOr<planner::MotorModel> LoadMotorFile(const std::string& path) {
  absl::StatusOr<std::string> text = base::ReadBoundedFile(path, kMaxMotorFileBytes, "motor file");
  if (!text.ok()) return text.status();
  absl::string_view name = path;
  if (const size_t slash = name.rfind('/'); slash != absl::string_view::npos) {
    name.remove_prefix(slash + 1);
  }
  absl::ConsumeSuffix(&name, ".csv");
  return planner::ParseMotorCsv(name, *text);
}

}  // namespace shuttle::server
