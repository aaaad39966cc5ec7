// The figures the README prints, read back so that a test can compare them
// with what it measures: a figure that drifts from the code fails the test
// that makes it (issue 25, item 9). Header-only; the README is
// SHUTTLE_SOURCE_DIR/README.md.
#pragma once

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace shuttle::testing {

// The numbers of the first table row that starts with "| `label` |" after
// the first line holding `marker` (its cells' leading numbers, in order:
// "| measured | 5.637 | 4.541 Hz |" gives 5.637, 4.541; "+0.76 %" gives
// 0.76). Empty when the marker or the row is missing.
inline std::vector<double> ReadmeTableRow(const std::string& readme_path,
                                          const std::string& marker, const std::string& label) {
  std::ifstream readme(readme_path);
  std::string line;
  bool after_marker = false;
  while (std::getline(readme, line)) {
    if (!after_marker) {
      after_marker = line.find(marker) != std::string::npos;
      continue;
    }
    if (line.rfind("| " + label + " |", 0) != 0) continue;
    std::vector<double> numbers;
    std::stringstream cells(line.substr(label.size() + 4));
    std::string cell;
    while (std::getline(cells, cell, '|')) {
      const char* text = cell.c_str();
      while (*text == ' ') ++text;
      char* end = nullptr;
      const double value = std::strtod(text, &end);
      if (end != text) numbers.push_back(value);
    }
    return numbers;
  }
  return {};
}

}  // namespace shuttle::testing
