// Writes a sweep's rows as its points arrive, so the client holds one batch
// at a time however big the grid: CSV (header, then a line per point), JSON
// lines (one point's proto3 JSON per line), or text (columns as wide as
// their header or first row; a later wider cell widens only its own line).
#pragma once

#include <cstdint>
#include <ostream>
#include <string>
#include <variant>
#include <vector>

#include "absl/strings/string_view.h"
#include "cli/format.h"
#include "cli/report.h"
#include "shuttle/v1/motion.pb.h"

namespace shuttle::cli {

class SweepRowWriter {
 public:
  SweepRowWriter(OutputFormat format, const SweepColumns& layout, std::ostream* out);

  // Writes one point's row (the header first, before the first row).
  void Write(const v1::SweepPoint& point);
  // Flushes; with `header_if_empty`, first writes the header if no row came
  // (CSV and text: an empty grid's output still names its columns).
  void Finish(bool header_if_empty);
  uint64_t rows() const { return rows_; }

 private:
  void WriteHeader(const std::vector<std::string>& first_row);
  // CSV cells appended to line_.
  void AppendCsv(double value);
  void AppendCsv(int64_t value);
  void AppendCsv(absl::string_view text);
  void AppendCsv(bool flag);
  void AppendCsv(std::monostate);
  void WriteText(const std::vector<std::string>& cells);

  const OutputFormat format_;
  const SweepColumns layout_;
  std::ostream* const out_;
  std::vector<size_t> widths_;  // text: column widths, fixed by the header and first row
  bool header_written_ = false;
  uint64_t rows_ = 0;
  std::string line_;  // reused between rows
};

}  // namespace shuttle::cli
