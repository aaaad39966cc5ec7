// The highest rate a motor can hold for a duty: indefinitely (its RMS
// torque within the rated curve, thermal.h) or for a run of given length
// from cold. The settings are the gentlest for each rate
// (rate_settings.h) and the heating is that of the cycle the axis really
// runs with them (vendor_cycle.h): moves, the drive's overhead and the
// dwell at rest.
#pragma once

#include <limits>
#include <string>

#include "absl/status/statusor.h"
#include "shuttle/planner/envelope.h"
#include "shuttle/planner/rate_settings.h"
#include "shuttle/planner/stage.h"
#include "shuttle/planner/thermal.h"
#include "shuttle/planner/trajectory.h"

namespace shuttle::planner {

// [s] A duty without end: the cycle must hold continuously.
inline constexpr double kContinuousDuty = std::numeric_limits<double>::infinity();

struct DutyRequest {
  // The stroke, dwell, delay and timing; its cycle_hz is the highest rate to
  // consider (e.g. the stroke's max rate).
  RateSettingsRequest settings;
  double duration_s = kContinuousDuty;  // [s] > 0 from cold, or kContinuousDuty
  ThermalOptions thermal;

  // The C++ that rebuilds this request, to paste into a test (request_code.h).
  std::string ToString() const;
};

struct DutyPlan {
  RateSettings settings;    // at the highest rate that holds the duty
  SampledTrajectory cycle;  // that rate's cycle as the axis runs it (vendor_cycle.h)
  ThermalCheck thermal;     // of `cycle`
  bool at_ceiling = false;  // the ceiling rate itself holds: heat does not bind
};

// Searches the rate in (0, request.settings.cycle_hz] (to a relative 1e-4)
// whose settings hold the duty. FAILED_PRECONDITION when the motor has no
// rated curve (thermal.h's error) or no rate down to a tenth of the
// ceiling holds it (slower moves than that are no longer what whole rpm
// and rpm/s can command to 0.5 %).
absl::StatusOr<DutyPlan> PlanForDuty(const StageModel& stage, const TorqueEnvelope& envelope,
                                     const DutyRequest& request);

}  // namespace shuttle::planner
