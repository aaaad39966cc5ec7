// A small table model and its two renderings: aligned text for people, CSV
// (RFC 4180) for scripts. Numbers keep their value so each rendering can
// choose its precision.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "absl/strings/string_view.h"

namespace shuttle::cli {

// One table cell: a text, or a number rendered per format.
class Cell {
 public:
  Cell() = default;
  Cell(const char* text) : text_(text) {}                            // NOLINT: implicit by design
  Cell(std::string text) : text_(std::move(text)) {}                 // NOLINT
  Cell(absl::string_view text) : text_(text) {}                      // NOLINT
  Cell(double number) : number_(number) {}                           // NOLINT
  Cell(int64_t number) : integer_(number) {}                         // NOLINT
  Cell(int32_t number) : integer_(number) {}                         // NOLINT
  Cell(uint64_t number) : integer_(static_cast<int64_t>(number)) {}  // NOLINT
  Cell(uint32_t number) : integer_(number) {}                        // NOLINT
  Cell(bool flag) : text_(flag ? "true" : "false") {}                // NOLINT

  // Returns the cell for a human: doubles with 6 significant digits.
  std::string Text() const;
  // Returns the cell for a script: doubles in the shortest form that reads back exactly.
  std::string Exact() const;

 private:
  std::string text_;
  std::optional<double> number_;
  std::optional<int64_t> integer_;
};

struct Table {
  std::vector<std::string> columns;
  std::vector<std::vector<Cell>> rows;  // each as long as `columns`

  bool empty() const { return columns.empty(); }
  // Appends a row, padded with empty cells or cut to the number of columns.
  void AddRow(std::vector<Cell> row);
  // Returns the index of `column`, or -1.
  int ColumnIndex(absl::string_view column) const;
};

// Renders a header line and aligned rows, two spaces between columns.
std::string RenderText(const Table& table);
// Renders a one-row table as "column  value" lines (used for a single result).
std::string RenderKeyValue(const Table& table);
// Renders the header and rows as CSV, exact numbers, CRLF-free ("\n" line ends).
std::string RenderCsv(const Table& table);
// Quotes `field` for CSV when it holds a comma, a quote or a line break.
std::string CsvField(absl::string_view field);

// Returns `a` with the columns of `b` it lacks appended and the rows of `b`
// added under the union of columns (missing cells empty).
Table MergeTables(const Table& a, const Table& b);

}  // namespace shuttle::cli
