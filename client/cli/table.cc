// Text and CSV rendering of a Table.
#include "cli/table.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <string>
#include <system_error>
#include <vector>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_replace.h"

namespace shuttle::cli {
namespace {

std::string ShortestRoundTrip(double value) {
  char buffer[64];
  const std::to_chars_result result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  if (result.ec != std::errc()) return absl::StrFormat("%.17g", value);
  return std::string(buffer, result.ptr);
}

}  // namespace

std::string Cell::Text() const {
  if (number_.has_value()) return absl::StrFormat("%.6g", *number_);
  if (integer_.has_value()) return absl::StrCat(*integer_);
  return text_;
}

std::string Cell::Exact() const {
  if (number_.has_value()) return ShortestRoundTrip(*number_);
  if (integer_.has_value()) return absl::StrCat(*integer_);
  return text_;
}

void Table::AddRow(std::vector<Cell> row) {
  row.resize(columns.size());
  rows.push_back(std::move(row));
}

int Table::ColumnIndex(absl::string_view column) const {
  for (size_t i = 0; i < columns.size(); ++i) {
    if (columns[i] == column) return static_cast<int>(i);
  }
  return -1;
}

std::string RenderText(const Table& table) {
  if (table.empty()) return "";
  std::vector<std::vector<std::string>> cells;
  cells.push_back(table.columns);
  for (const auto& row : table.rows) {
    std::vector<std::string> line;
    for (const Cell& cell : row) line.push_back(cell.Text());
    cells.push_back(std::move(line));
  }
  std::vector<size_t> widths(table.columns.size(), 0);
  for (const auto& line : cells) {
    for (size_t i = 0; i < line.size(); ++i) widths[i] = std::max(widths[i], line[i].size());
  }
  std::string out;
  for (const auto& line : cells) {
    std::string text;
    for (size_t i = 0; i < line.size(); ++i) {
      if (i + 1 == line.size()) {
        absl::StrAppend(&text, line[i]);
      } else {
        absl::StrAppend(&text, line[i], std::string(widths[i] - line[i].size() + 2, ' '));
      }
    }
    text.erase(text.find_last_not_of(' ') + 1);
    absl::StrAppend(&out, text, "\n");
  }
  return out;
}

std::string RenderKeyValue(const Table& table) {
  if (table.empty() || table.rows.empty()) return RenderText(table);
  size_t width = 0;
  for (const std::string& column : table.columns) width = std::max(width, column.size());
  std::string out;
  const auto& row = table.rows.front();
  for (size_t i = 0; i < table.columns.size(); ++i) {
    const std::string value = row[i].Text();
    absl::StrAppend(&out, table.columns[i],
                    value.empty() ? "" : std::string(width - table.columns[i].size() + 2, ' '),
                    value, "\n");
  }
  return out;
}

std::string CsvField(absl::string_view field) {
  if (!absl::StrContains(field, ',') && !absl::StrContains(field, '"') &&
      !absl::StrContains(field, '\n') && !absl::StrContains(field, '\r')) {
    return std::string(field);
  }
  return absl::StrCat("\"", absl::StrReplaceAll(field, {{"\"", "\"\""}}), "\"");
}

std::string RenderCsv(const Table& table) {
  if (table.empty()) return "";
  std::string out;
  std::vector<std::string> fields;
  for (const std::string& column : table.columns) fields.push_back(CsvField(column));
  absl::StrAppend(&out, absl::StrJoin(fields, ","), "\n");
  for (const auto& row : table.rows) {
    fields.clear();
    for (const Cell& cell : row) fields.push_back(CsvField(cell.Exact()));
    absl::StrAppend(&out, absl::StrJoin(fields, ","), "\n");
  }
  return out;
}

Table MergeTables(const Table& a, const Table& b) {
  Table merged = a;
  std::vector<int> positions;
  for (const std::string& column : b.columns) {
    int index = merged.ColumnIndex(column);
    if (index < 0) {
      merged.columns.push_back(column);
      index = static_cast<int>(merged.columns.size()) - 1;
    }
    positions.push_back(index);
  }
  for (auto& row : merged.rows) row.resize(merged.columns.size());
  for (const auto& row : b.rows) {
    std::vector<Cell> placed(merged.columns.size());
    for (size_t i = 0; i < row.size() && i < positions.size(); ++i) placed[positions[i]] = row[i];
    merged.rows.push_back(std::move(placed));
  }
  return merged;
}

}  // namespace shuttle::cli
