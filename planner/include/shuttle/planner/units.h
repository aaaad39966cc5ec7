// Unit conversions used at the edges of the planner (API fields, vendor
// settings, CLI flags). Everything inside the planner is SI.
#pragma once

#include <cmath>

namespace shuttle::planner {

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kTwoPi = 2.0 * kPi;
inline constexpr double kKgPerLb = 0.45359237;  // exact, by definition

// [rpm] -> [rad/s]
constexpr double RpmToRadPerS(double rpm) { return rpm * kTwoPi / 60.0; }
// [rad/s] -> [rpm]
constexpr double RadPerSToRpm(double rad_per_s) { return rad_per_s * 60.0 / kTwoPi; }
// [rpm/s] -> [rad/s^2]
constexpr double RpmPerSToRadPerS2(double rpm_per_s) { return rpm_per_s * kTwoPi / 60.0; }
// [rad/s^2] -> [rpm/s]
constexpr double RadPerS2ToRpmPerS(double rad_per_s2) { return rad_per_s2 * 60.0 / kTwoPi; }
// [lb] -> [kg]
constexpr double LbToKg(double lb) { return lb * kKgPerLb; }

}  // namespace shuttle::planner
