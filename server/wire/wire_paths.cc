// C++ field paths to wire paths.
#include "shuttle/server/wire/wire_paths.h"

#include <optional>
#include <utility>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_replace.h"
#include "absl/strings/strip.h"
#include "shuttle/base/field_error.h"

namespace shuttle::server {
namespace {

// True when `prefix` is `path` or its leading whole segments.
bool StartsWithSegments(absl::string_view path, absl::string_view prefix) {
  if (prefix.empty()) return true;
  if (!absl::StartsWith(path, prefix)) return false;
  return path.size() == prefix.size() || path[prefix.size()] == '.' || path[prefix.size()] == '[';
}

}  // namespace

std::string WireFieldPath(const std::string& cpp_path) {
  // Where the planner's struct and the request message part ways: each pair
  // is a path fragment and its wire spelling, replaced wherever it occurs
  // (the fragments occur in no other field's name).
  static const std::pair<const char*, const char*> kRenames[] = {
      {".points[", "["},            // TorqueSpeedCurve::points -> repeated CurvePoint
      {"load_mass_kg", "load_kg"},  // StageModel
      {"measured_inertia_kg_m2", "effective_inertia_kg_m2"},
      {"measured_coulomb_n_m", "coulomb_torque_n_m"},
  };
  std::string path = cpp_path;
  for (const auto& [from, to] : kRenames) path = absl::StrReplaceAll(path, {{from, to}});
  return path;
}

absl::Status FromRequest(const absl::Status& status, absl::Span<const FieldOrigin> origins) {
  std::optional<base::FieldError> error = base::FieldErrorOf(status);
  if (!error) return status;
  const FieldOrigin* best = nullptr;
  for (const FieldOrigin& origin : origins) {
    if (StartsWithSegments(error->path, origin.cpp) &&
        (best == nullptr || origin.cpp.size() > best->cpp.size())) {
      best = &origin;
    }
  }
  if (best == nullptr) return status;
  absl::string_view rest = absl::string_view(error->path).substr(best->cpp.size());
  if (best->cpp.empty() && !rest.empty() && best->wire.size() > 0) {
    error->path = absl::StrCat(best->wire, rest[0] == '[' ? "" : ".", rest);
  } else if (best->wire.empty()) {
    absl::ConsumePrefix(&rest, ".");
    error->path = std::string(rest);
  } else {
    error->path = absl::StrCat(best->wire, rest);
  }
  absl::Status rooted = base::FieldStatus(status.code(), *std::move(error));
  status.ForEachPayload([&rooted](absl::string_view url, const absl::Cord& payload) {
    if (!rooted.GetPayload(url).has_value()) rooted.SetPayload(url, payload);
  });
  return rooted;
}

std::vector<FieldOrigin> PlanGoalOrigins(absl::string_view goal) {
  return {{"stage", "stage"},
          {"options", "options"},
          {"options.planner", "options"},
          {"options.timing", "options"},
          {"torque_level", "options.torque_level"},
          {"", goal}};
}

absl::Status AtGoal(const absl::Status& status, absl::string_view goal,
                    absl::Span<const FieldOrigin> extra) {
  if (status.ok()) return status;
  std::vector<FieldOrigin> origins = PlanGoalOrigins(goal);
  origins.insert(origins.end(), extra.begin(), extra.end());
  return FromRequest(status, origins);
}

}  // namespace shuttle::server
