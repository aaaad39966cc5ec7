// Streaming output of a sweep's rows.
#include "cli/sweep_writer.h"

#include <algorithm>
#include <charconv>
#include <system_error>

#include "absl/strings/str_cat.h"
#include "cli/table.h"

namespace shuttle::cli {

SweepRowWriter::SweepRowWriter(OutputFormat format, const SweepColumns& layout, std::ostream* out)
    : format_(format), layout_(layout), out_(out) {}

void SweepRowWriter::Write(const v1::SweepPoint& point) {
  ++rows_;
  if (format_ == OutputFormat::kJson) {
    *out_ << MessageJson(point, /*pretty=*/false) << '\n';
    return;
  }
  if (format_ == OutputFormat::kCsv) {
    // Straight into the line, as Cell::Exact and CsvField would render it.
    if (!header_written_) WriteHeader({});
    line_.clear();
    bool first = true;
    VisitSweepRow(point, layout_, [&](auto value) {
      if (!first) line_ += ',';
      first = false;
      AppendCsv(value);
    });
    line_ += '\n';
    *out_ << line_;
    return;
  }
  const std::vector<Cell> row = SweepRow(point, layout_);
  std::vector<std::string> cells;
  cells.reserve(row.size());
  for (const Cell& cell : row) cells.push_back(cell.Text());
  if (!header_written_) WriteHeader(cells);
  WriteText(cells);
}

void SweepRowWriter::AppendCsv(double value) {
  char buffer[64];
  const std::to_chars_result r = std::to_chars(buffer, buffer + sizeof buffer, value);
  if (r.ec == std::errc()) {
    line_.append(buffer, r.ptr);
  } else {
    line_ += Cell(value).Exact();
  }
}

void SweepRowWriter::AppendCsv(int64_t value) { absl::StrAppend(&line_, value); }

void SweepRowWriter::AppendCsv(absl::string_view text) {
  if (text.find_first_of(",\"\n\r") == absl::string_view::npos) {
    line_.append(text.data(), text.size());
  } else {
    line_ += CsvField(text);
  }
}

void SweepRowWriter::AppendCsv(bool flag) { line_ += flag ? "true" : "false"; }

void SweepRowWriter::AppendCsv(std::monostate) {}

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
