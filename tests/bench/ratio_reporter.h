// A console reporter that, after the runs, prints the ratio of each
// "<name>/reference" benchmark's time per item to its "<name>/closed_form"
// twin: the speed-up measured in the same process.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "benchmark/benchmark.h"

namespace shuttle::bench {

class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override;
  void Finalize() override;

 private:
  std::map<std::string, double> seconds_per_item_;  // by benchmark name
};

}  // namespace shuttle::bench
