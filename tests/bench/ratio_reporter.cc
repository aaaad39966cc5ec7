// Collects per-item times and prints reference / closed-form ratios.
#include "ratio_reporter.h"

#include <cstdio>

namespace shuttle::bench {

void RatioReporter::ReportRuns(const std::vector<Run>& runs) {
  ConsoleReporter::ReportRuns(runs);
  for (const Run& run : runs) {
    if (run.run_type != Run::RT_Iteration && run.aggregate_name != "median") continue;
    std::string name = run.run_name.function_name;
    const auto items = run.counters.find("items_per_second");
    const double per_item = items != run.counters.end() && items->second.value > 0
                                ? 1.0 / items->second.value
                                : run.GetAdjustedRealTime() * 1e-9;  // ns -> s
    seconds_per_item_[name] = per_item;
  }
}

void RatioReporter::Finalize() {
  ConsoleReporter::Finalize();
  std::printf("\nspeed-up of the closed forms over the fixed-step reference (same process):\n");
  for (const auto& [name, reference] : seconds_per_item_) {
    const std::string suffix = "/reference";
    if (name.size() < suffix.size() || name.compare(name.size() - suffix.size(), suffix.size(),
                                                    suffix) != 0) {
      continue;
    }
    const std::string base = name.substr(0, name.size() - suffix.size());
    const auto closed = seconds_per_item_.find(base + "/closed_form");
    if (closed == seconds_per_item_.end()) continue;
    std::printf("  %-28s closed form %10.3f us, reference %12.3f us: %9.1fx\n", base.c_str(),
                closed->second * 1e6, reference * 1e6, reference / closed->second);
  }
}

}  // namespace shuttle::bench
