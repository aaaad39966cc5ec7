// Entry point for the property tests: --cases=N and --seed=S choose how many
// random cases run and from which seed (a few hundred in ctest, millions on
// demand); every other flag goes to GoogleTest.
#include <cstdlib>
#include <cstring>
#include <iostream>

#include "gtest/gtest.h"
#include "test_support.h"

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  auto& config = shuttle::planner::testing::Properties();
  for (int i = 1; i < argc; ++i) {
    if (std::strncmp(argv[i], "--cases=", 8) == 0) config.cases = std::atoi(argv[i] + 8);
    if (std::strncmp(argv[i], "--seed=", 7) == 0) config.seed = std::strtoull(argv[i] + 7, nullptr, 10);
  }
  std::cout << "property tests: " << config.cases << " cases from seed " << config.seed << "\n";
  return RUN_ALL_TESTS();
}
