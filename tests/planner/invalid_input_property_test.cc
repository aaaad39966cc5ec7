// Seeded randomized bad input: stages and requests with extreme or broken
// values (huge and tiny masses and leads, one-point curves, duplicate speeds,
// zero torque, NaN, infinities, negative numbers). Every call either fails
// with INVALID_ARGUMENT / OUT_OF_RANGE naming a field, or succeeds with
// finite numbers; nothing crashes.
#include <cmath>
#include <limits>
#include <random>

#include "gtest/gtest.h"
#include "shuttle/planner/full_planner.h"
#include "shuttle/planner/servo_planner.h"
#include "shuttle/planner/vendor.h"
#include "test_support.h"

namespace shuttle::planner {
namespace {

using testing::Properties;
using testing::RandomStage;
using testing::StageToCode;

// A value from a menu of troublemakers, or a random magnitude.
double Nasty(std::mt19937_64& rng) {
  static const double kMenu[] = {0.0,
                                 -1.0,
                                 1e-300,
                                 5e-324,
                                 1e300,
                                 std::numeric_limits<double>::infinity(),
                                 -std::numeric_limits<double>::infinity(),
                                 std::numeric_limits<double>::quiet_NaN(),
                                 1e-12,
                                 1e12};
  std::uniform_int_distribution<int> pick(0, 12);
  const int i = pick(rng);
  if (i < 10) return kMenu[i];
  return std::pow(10.0, std::uniform_real_distribution<double>(-15, 15)(rng));
}

// Spoils one or two fields of a valid stage.
void Spoil(StageModel& s, std::mt19937_64& rng) {
  std::uniform_int_distribution<int> which(0, 13);
  for (int k = 0; k < 2; ++k) {
    switch (which(rng)) {
      case 0: s.platform_mass_kg = Nasty(rng); break;
      case 1: s.load_mass_kg = Nasty(rng); break;
      case 2: s.screw.lead_m = Nasty(rng); break;
      case 3: s.motor.peak.points.resize(1); break;  // one-point curve
      case 4:
        if (s.motor.peak.points.size() > 1) s.motor.peak.points[1].speed_rpm = 0.0;  // duplicate
        break;
      case 5:
        for (auto& p : s.motor.peak.points) p.torque_n_m = 0.0;  // zero torque
        break;
      case 6: s.motor.peak.points.back().torque_n_m = Nasty(rng); break;
      case 7: s.motor.peak.points.back().speed_rpm = Nasty(rng); break;
      case 8: s.motor.rotor_inertia_kg_m2 = Nasty(rng); break;
      case 9: s.motor.max_speed_rpm = Nasty(rng); break;
      case 10: s.viscous_damping_n_m_s_per_rad = Nasty(rng); break;
      case 11: s.rail_friction_coefficient = Nasty(rng); break;
      case 12: s.torque_floor_n_m = Nasty(rng); break;
      default: s.screw.diameter_m = Nasty(rng); break;
    }
  }
}

void ExpectCleanFailureOrFinite(const absl::Status& status, std::initializer_list<double> values) {
  if (!status.ok()) {
    EXPECT_TRUE(status.code() == absl::StatusCode::kInvalidArgument ||
                status.code() == absl::StatusCode::kOutOfRange)
        << status;
    // "field = value: why" or "field: why", the field a path without spaces.
    const std::string message(status.message());
    const size_t end = std::min(message.find(" = "), message.find(": "));
    EXPECT_TRUE(end != std::string::npos && end > 0 &&
                message.substr(0, end).find(' ') == std::string::npos)
        << "names a field: " << status;
    return;
  }
  for (double v : values) EXPECT_TRUE(std::isfinite(v)) << v;
}

TEST(InvalidInputProperty, BadStagesAndRequestsFailCleanlyOrGiveFiniteResults) {
  std::mt19937_64 rng(Properties().seed ^ 0xbad);
  for (int i = 0; i < Properties().cases; ++i) {
    StageModel stage = RandomStage(rng);
    Spoil(stage, rng);
    SCOPED_TRACE(::testing::Message() << "case " << i << ":\n" << StageToCode(stage));
    const double stroke = Nasty(rng) > 1.0 ? 0.04 : Nasty(rng);
    const double rate = Nasty(rng) > 1.0 ? 2.0 : Nasty(rng);

    const auto max_rate = PlanMaxRate(stage, {stroke, {}});
    ExpectCleanFailureOrFinite(max_rate.status(),
                               max_rate.ok() ? std::initializer_list<double>{
                                                   max_rate->cycle_hz, max_rate->stroke_m,
                                                   max_rate->prediction.predicted_cycle_hz}
                                             : std::initializer_list<double>{});
    const auto for_rate = PlanStrokeForRate(stage, {rate, {}});
    ExpectCleanFailureOrFinite(for_rate.status(),
                               for_rate.ok() ? std::initializer_list<double>{for_rate->stroke_m}
                                             : std::initializer_list<double>{});
    FixedRateRequest request;
    request.stroke_m = stroke;
    request.cycle_hz = rate;
    request.options.mode = rng() % 2 ? PlannerMode::kPaper : PlannerMode::kPhysical;
    const auto fixed = PlanFixedRate(stage, request);
    if (fixed.ok()) {
      EXPECT_TRUE(fixed->real.position_m.allFinite());
      EXPECT_TRUE(fixed->real.motor_torque_n_m.allFinite());
    } else {
      ExpectCleanFailureOrFinite(fixed.status(), {});
    }
    VendorSettings vs{static_cast<int64_t>(Nasty(rng) > 1 ? 19200 : -5), 3000 * std::fabs(std::sin(i)) + Nasty(rng),
                      Nasty(rng), 1.0, 0.0};
    const auto predicted = PredictVendorCycle(stage, EnvelopeOptions{}, vs);
    ExpectCleanFailureOrFinite(predicted.status(),
                               predicted.ok() ? std::initializer_list<double>{
                                                    predicted->predicted_cycle_hz,
                                                    predicted->move_time_s}
                                              : std::initializer_list<double>{});
    if (::testing::Test::HasFailure()) return;
  }
}

}  // namespace
}  // namespace shuttle::planner
