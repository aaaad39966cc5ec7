// Shared test helpers for the planner: tolerance assertions, random valid
// stages for property tests, and the property-test configuration.
#pragma once

#include <cstdint>
#include <random>
#include <string>

#include "gtest/gtest.h"
#include "shuttle/planner/stage.h"

namespace shuttle::planner::testing {

// Passes when |actual - expected| <= rel_tol * |expected|, saying by how much otherwise.
::testing::AssertionResult NearRelative(double actual, double expected, double rel_tol);

// Property-test settings: how many random cases and from which seed. Set by
// property_main.cc from argv (--cases=N --seed=S); defaults keep ctest quick.
struct PropertyConfig {
  int cases = 200;
  uint64_t seed = 20241212;
};
PropertyConfig& Properties();

// A random but valid stage: a motor curve of 1 to 6 points (non-increasing
// torque), masses, lead, friction and floor over wide ranges.
StageModel RandomStage(std::mt19937_64& rng);

// The stage as C++ that rebuilds it, to paste into a test as a reproducer.
std::string StageToCode(const StageModel& stage);

}  // namespace shuttle::planner::testing
