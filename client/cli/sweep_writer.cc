// Streaming output of a sweep's rows.
#include "cli/sweep_writer.h"

#include <algorithm>

#include "absl/strings/str_cat.h"
#include "cli/table.h"

namespace shuttle::cli {

SweepRowWriter::SweepRowWriter(OutputFormat format, const SweepColumns& layout,
                               std::ostream* out)
    : format_(format), layout_(layout), out_(out) {}

void SweepRowWriter::Write(const v1::SweepPoint& point) {
  ++rows_;
  if (format_ == OutputFormat::kJson) {
    *out_ << MessageJson(point, /*pretty=*/false) << '\n';
    return;
  }
  const std::vector<Cell> row = SweepRow(point, layout_);
  if (format_ == OutputFormat::kCsv) {
    if (!header_written_) WriteHeader({});
    line_.clear();
    for (size_t i = 0; i < row.size(); ++i) {
      if (i > 0) line_ += ',';
      line_ += CsvField(row[i].Exact());
    }
    line_ += '\n';
    *out_ << line_;
    return;
  }
  std::vector<std::string> cells;
  cells.reserve(row.size());
  for (const Cell& cell : row) cells.push_back(cell.Text());
  if (!header_written_) WriteHeader(cells);
  WriteText(cells);
}

void SweepRowWriter::Finish(bool header_if_empty) {
  if (header_if_empty && !header_written_ && format_ != OutputFormat::kJson) WriteHeader({});
  out_->flush();
}

void SweepRowWriter::WriteHeader(const std::vector<std::string>& first_row) {
  header_written_ = true;
  const std::vector<std::string> header = SweepHeader(layout_);
  if (format_ == OutputFormat::kCsv) {
    line_.clear();
    for (size_t i = 0; i < header.size(); ++i) {
      if (i > 0) line_ += ',';
      line_ += CsvField(header[i]);
    }
    *out_ << line_ << '\n';
    return;
  }
  widths_.assign(header.size(), 0);
  for (size_t i = 0; i < header.size(); ++i) {
    widths_[i] = std::max(header[i].size(), i < first_row.size() ? first_row[i].size() : 0);
  }
  WriteText(header);
}

void SweepRowWriter::WriteText(const std::vector<std::string>& cells) {
  line_.clear();
  for (size_t i = 0; i < cells.size(); ++i) {
    line_ += cells[i];
    if (i + 1 < cells.size() && i < widths_.size()) {
      line_.append(widths_[i] > cells[i].size() ? widths_[i] - cells[i].size() + 2 : 2, ' ');
    }
  }
  line_.erase(line_.find_last_not_of(' ') + 1);
  line_ += '\n';
  *out_ << line_;
}

}  // namespace shuttle::cli
