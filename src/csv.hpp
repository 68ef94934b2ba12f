#pragma once
/// @file
/// Comma-separated tables for the ehctl tool.
///
/// Reading: the first non-blank line is the header (column names; blanks around
/// names are ignored); every further non-blank line is a row with as many cells as
/// the header. Columns are found by name, so their order does not matter and extra
/// columns are ignored. Errors are `InputError`s naming `file:line:column` (1-based;
/// the column is the character position of the cell, as compilers do) and the
/// column name. The path "-" reads standard input.
///
/// Writing: a header line, then one line per row, numbers in the shortest
/// round-trip form of number_format.hpp. The path "-" writes standard output.

#include <cstddef>
#include <fstream>
#include <initializer_list>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "output_file.hpp"

namespace ehctl::cli {

class CsvTable {
 public:
  struct Row {
    std::size_t line = 0;                  ///< 1-based line number in the file
    std::vector<std::string> cells;        ///< raw cell text
    std::vector<std::size_t> cell_column;  ///< 1-based character column of each cell
  };

  /// Read and split `path`; throws InputError when it cannot be opened, is empty, has
  /// no data rows, or a row has the wrong number of cells.
  static CsvTable read(const std::string& path);

  const std::string& path() const { return path_; }
  const std::vector<std::string>& header() const { return header_; }
  std::size_t row_count() const { return rows_.size(); }
  const std::vector<Row>& rows() const { return rows_; }

  /// Throws InputError "file:line: missing column 'name'" listing the header.
  void require_columns(const std::vector<std::string>& names) const;

  /// The column `name` as finite doubles; throws InputError at the first cell that is
  /// not a number or not finite.
  std::vector<double> numbers(const std::string& name) const;

  /// The column `name` as integers (e.g. a run index); a cell must be a whole number.
  std::vector<int> integers(const std::string& name) const;

  /// "file:line:column" of the cell of row `row` in column `name` (for messages).
  std::string where(std::size_t row, const std::string& name) const;
  /// "file:line" of row `row`.
  std::string where(std::size_t row) const;

 private:
  std::size_t index_of(const std::string& name) const;

  std::string path_;
  std::size_t header_line_ = 1;
  std::vector<std::string> header_;
  std::vector<Row> rows_;
};

/// Rows of numbers written as CSV, through an OutputFile (temporary file renamed into
/// place by close(); nothing is left behind if close() is never reached). Throws
/// RunError when the file cannot be written.
class CsvWriter {
 public:
  CsvWriter(const std::string& path, const std::vector<std::string>& header);
  void row(std::initializer_list<double> values);
  /// Write out and move into place; throws RunError if anything failed.
  void close();

 private:
  OutputFile file_;
  std::size_t columns_ = 0;
  std::string line_;
};

/// Write `text` to `path` ("-" = standard output) as an OutputFile; throws RunError
/// on failure. Used by the commands that write YAML or JSON.
void write_text_file(const std::string& path, const std::string& text);

}  // namespace ehctl::cli
