// The axes' latest saved calibrations, from the run store once, then memory.
#include "shuttle/server/motion/axis_calibration.h"

#include <mutex>
#include <vector>

#include "spdlog/spdlog.h"

namespace shuttle::server {

void LoadLatestCalibrations(ServiceContext& context) {
  for (const std::string& axis : context.axes.Names()) {
    absl::StatusOr<std::vector<CalibrationRecord>> latest =
        context.runs->ListCalibrationRecords(axis, 1);
    std::optional<CalibrationRecord> found;
    if (!latest.ok()) {
      spdlog::warn("axis {}: its saved calibration cannot be read ({}); predicting without it",
                   axis, std::string(latest.status().message()));
    } else if (!latest->empty()) {
      found = latest->front();
    }
    std::lock_guard<std::mutex> lock(context.calibrations_mutex);
    context.latest_calibrations[axis] = std::move(found);
  }
}

std::optional<CalibrationRecord> LatestCalibration(ServiceContext& context,
                                                   const std::string& axis) {
  std::lock_guard<std::mutex> lock(context.calibrations_mutex);
  if (auto it = context.latest_calibrations.find(axis); it != context.latest_calibrations.end()) {
    return it->second;
  }
  return std::nullopt;
}

std::optional<double> CalibrationCorrectionMs(ServiceContext& context, const std::string& axis) {
  const std::optional<CalibrationRecord> latest = LatestCalibration(context, axis);
  if (!latest.has_value()) return std::nullopt;
  return latest->overhead_correction_ms;
}

}  // namespace shuttle::server
