// The fleet file of `shuttlectl fleet run` (fleet_file.h), read with yaml-cpp.
#include "cli/fleet_file.h"

#include "cli/targets.h"

#include <yaml-cpp/yaml.h>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"

namespace shuttle::cli {
namespace {

constexpr const char* kStageKeys[] = {
    "name",   "target", "axis",  "stroke", "rate",
    "cycles", "load",   "dwell", "duty",   "allow_shorter_stroke",
    "detach", "stop_if_rate_drift", "drift_baseline", "stop_if_following_error",
    "stop_if_peak_torque", "max_duration", "stop_if_rms_over_rated"};

absl::Status StageError(size_t index, const std::string& what) {
  return absl::InvalidArgumentError(absl::StrCat("fleet file: stages[", index, "]: ", what));
}

}  // namespace

absl::StatusOr<std::vector<FleetStage>> ParseFleetStages(absl::string_view yaml) {
  YAML::Node root;
  try {
    root = YAML::Load(std::string(yaml));
  } catch (const YAML::Exception& e) {
    return absl::InvalidArgumentError(absl::StrCat("fleet file: not YAML: ", e.what()));
  }
  if (!root.IsMap() || !root["stages"] || !root["stages"].IsSequence()) {
    return absl::InvalidArgumentError(
        "fleet file: expected a map with 'stages:', a list of stages (target, stroke, rate, "
        "cycles, ...)");
  }
  try {
    for (const auto& entry : root) {
      const std::string key = entry.first.as<std::string>();
      if (key != "stages") {
        return absl::InvalidArgumentError(
            absl::StrCat("fleet file: unknown key '", key, "'; valid keys: stages"));
      }
    }
  } catch (const YAML::Exception& e) {
    return absl::InvalidArgumentError(absl::StrCat("fleet file: ", e.what()));
  }
  if (root["stages"].size() > kMaxTargets) {
    return absl::InvalidArgumentError(absl::StrCat("fleet file: ", root["stages"].size(),
                                                   " stages, more than the ", kMaxTargets,
                                                   " one command goes to"));
  }
  std::vector<FleetStage> stages;
  size_t index = 0;
  for (const YAML::Node& node : root["stages"]) {
    if (!node.IsMap()) return StageError(index, "expected a map of keys");
    FleetStage stage;
    try {
      for (const auto& entry : node) {
        const std::string key = entry.first.as<std::string>();
        if (!entry.second.IsScalar()) return StageError(index, absl::StrCat(key, ": a value"));
        const std::string value = entry.second.as<std::string>();
        ExecuteFlags& f = stage.flags;
        if (key == "name") {
          stage.name = value;
        } else if (key == "target") {
          stage.target = value;
        } else if (key == "axis") {
          f.axis = value;
        } else if (key == "stroke") {
          f.plan.goal.stroke = value;
        } else if (key == "rate") {
          f.plan.goal.rate = value;
        } else if (key == "cycles") {
          f.cycles = entry.second.as<int>();
        } else if (key == "load") {
          f.plan.stage.load = value;
        } else if (key == "dwell") {
          f.plan.options.dwell = value;
        } else if (key == "duty") {
          f.plan.goal.duty = value;
        } else if (key == "allow_shorter_stroke") {
          f.plan.goal.allow_shorter_stroke = entry.second.as<bool>();
        } else if (key == "detach") {
          f.detach = entry.second.as<bool>();
        } else if (key == "stop_if_rate_drift") {
          f.stop_if_rate_drift = value;
        } else if (key == "drift_baseline") {
          f.drift_baseline = entry.second.as<int>();
        } else if (key == "stop_if_following_error") {
          f.stop_if_following_error = value;
        } else if (key == "stop_if_peak_torque") {
          f.stop_if_peak_torque = value;
        } else if (key == "max_duration") {
          f.max_duration = value;
        } else if (key == "stop_if_rms_over_rated") {
          f.stop_if_rms_over_rated = value;
        } else {
          return StageError(index, absl::StrCat("unknown key '", key, "'; valid keys: ",
                                                absl::StrJoin(kStageKeys, ", ")));
        }
      }
    } catch (const YAML::Exception& e) {
      return StageError(index, e.what());
    }
    if (stage.target.empty()) return StageError(index, "target: required, host:port");
    if (stage.flags.plan.goal.stroke.empty() && stage.flags.plan.goal.rate.empty()) {
      return StageError(index, "stroke or rate: required");
    }
    if (stage.flags.plan.goal.rate.empty() && !stage.flags.plan.goal.stroke.empty()) {
      stage.flags.plan.goal.rate = "max";
    }
    if (stage.name.empty()) stage.name = stage.target;
    stages.push_back(std::move(stage));
    ++index;
  }
  if (stages.empty()) return absl::InvalidArgumentError("fleet file: no stages");
  return stages;
}

}  // namespace shuttle::cli
