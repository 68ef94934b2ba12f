#include "csv.hpp"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <numeric>
#include <stdexcept>

#include "errors.hpp"
#include "input_limits.hpp"
#include "number_format.hpp"

namespace ehctl::cli {
namespace {

bool is_blank(const std::string& line) { return trim(line).empty(); }

// Split one line at commas; cells keep their text (trimmed) and their 1-based column.
void split_line(const std::string& line, std::vector<std::string>& cells,
                std::vector<std::size_t>& columns) {
  cells.clear();
  columns.clear();
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    const std::size_t end = comma == std::string::npos ? line.size() : comma;
    const std::string_view raw(line.data() + start, end - start);
    const std::string_view cell = trim(raw);
    // Column of the first character of the cell text (or of the empty cell).
    const std::size_t offset =
        cell.empty() ? 0 : static_cast<std::size_t>(cell.data() - raw.data());
    cells.emplace_back(cell);
    columns.push_back(start + offset + 1);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
}

// Names non-empty and unique; duplicates found by sorting (n log n, the header may be
// a megabyte of short names). The first duplicate in line order is reported.
void check_header(const std::string& path, std::size_t line_number,
                  const std::vector<std::string>& cells, const std::vector<std::size_t>& columns) {
  auto where = [&](std::size_t i) {
    return path + ":" + std::to_string(line_number) + ":" + std::to_string(columns[i]);
  };
  for (std::size_t i = 0; i < cells.size(); ++i)
    if (cells[i].empty()) throw InputError(where(i) + ": empty column name in the header");
  std::vector<std::size_t> order(cells.size());
  std::iota(order.begin(), order.end(), std::size_t(0));
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return cells[a] < cells[b]; });
  std::size_t first_duplicate = cells.size();
  for (std::size_t k = 1; k < order.size(); ++k) {
    if (cells[order[k]] == cells[order[k - 1]]) first_duplicate = std::min(first_duplicate, order[k]);
  }
  if (first_duplicate < cells.size()) {
    throw InputError(where(first_duplicate) + ": duplicate column '" + cells[first_duplicate] +
                     "' in the header");
  }
}

}  // namespace

CsvTable CsvTable::read(const std::string& path) {
  CsvTable table;
  table.path_ = display_name(path);
  LineReader in(path, InputLimits::kMaxLineBytes, InputLimits::kMaxCsvBytes);

  std::string line;
  bool have_header = false;
  std::vector<std::string> cells;
  std::vector<std::size_t> columns;
  while (in.next(line)) {
    const std::size_t line_number = in.line_number();
    if (line_number == 1 && line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);  // UTF-8 BOM
    if (is_blank(line)) continue;
    split_line(line, cells, columns);
    if (!have_header) {
      have_header = true;
      table.header_line_ = line_number;
      check_header(table.path_, line_number, cells, columns);
      table.header_ = cells;
      continue;
    }
    if (cells.size() != table.header_.size()) {
      throw InputError(table.path_ + ":" + std::to_string(line_number) + ": expected " +
                       std::to_string(table.header_.size()) + " cells (header: " +
                       join(table.header_, ",") + "), found " + std::to_string(cells.size()));
    }
    if (table.rows_.size() == InputLimits::kMaxCsvRows) {
      throw InputError(table.path_ + ":" + std::to_string(line_number) + ": more than " +
                       std::to_string(InputLimits::kMaxCsvRows) +
                       " data rows, the limit of a CSV table");
    }
    table.rows_.push_back(Row{line_number, cells, columns});
  }
  if (!have_header) throw InputError(table.path_ + ": empty file (expected a header line)");
  if (table.rows_.empty()) {
    throw InputError(table.path_ + ":" + std::to_string(table.header_line_) +
                     ": no data rows after the header");
  }
  return table;
}

std::size_t CsvTable::index_of(const std::string& name) const {
  for (std::size_t i = 0; i < header_.size(); ++i)
    if (header_[i] == name) return i;
  throw InputError(path_ + ":" + std::to_string(header_line_) + ": missing column '" + name +
                   "' (header has: " + join(header_, ",") + ")");
}

void CsvTable::require_columns(const std::vector<std::string>& names) const {
  for (const auto& name : names) {
    try {
      (void)index_of(name);
    } catch (const InputError&) {
      throw InputError(path_ + ":" + std::to_string(header_line_) + ": missing column '" + name +
                       "' (need columns " + join(names, ",") +
                       "; header has: " + join(header_, ",") + ")");
    }
  }
}

std::string CsvTable::where(std::size_t row) const {
  return path_ + ":" + std::to_string(rows_.at(row).line);
}

std::string CsvTable::where(std::size_t row, const std::string& name) const {
  const Row& r = rows_.at(row);
  return path_ + ":" + std::to_string(r.line) + ":" + std::to_string(r.cell_column[index_of(name)]);
}

std::vector<double> CsvTable::numbers(const std::string& name) const {
  const std::size_t column = index_of(name);
  std::vector<double> out;
  out.reserve(rows_.size());
  for (std::size_t k = 0; k < rows_.size(); ++k) {
    const std::string& cell = rows_[k].cells[column];
    double value = 0;
    if (!parse_double(cell, value)) {
      throw InputError(where(k, name) + ": column '" + name + "': '" + cell + "' is not a number");
    }
    if (!std::isfinite(value)) {
      throw InputError(where(k, name) + ": column '" + name + "': '" + cell +
                       "' is not finite (NaN and infinity are not allowed)");
    }
    out.push_back(value);
  }
  return out;
}

std::vector<int> CsvTable::integers(const std::string& name) const {
  const std::vector<double> values = numbers(name);
  std::vector<int> out;
  out.reserve(values.size());
  for (std::size_t k = 0; k < values.size(); ++k) {
    const double v = values[k];
    if (v != std::floor(v) || std::abs(v) > 1e9) {
      throw InputError(where(k, name) + ": column '" + name + "': '" +
                       rows_[k].cells[index_of(name)] + "' is not a whole number");
    }
    out.push_back(static_cast<int>(v));
  }
  return out;
}

CsvWriter::CsvWriter(const std::string& path, const std::vector<std::string>& header)
    : file_(path), columns_(header.size()) {
  file_.write(join(header, ",") + "\n");
}

void CsvWriter::row(std::initializer_list<double> values) {
  if (values.size() != columns_) throw std::logic_error("CsvWriter: row width differs from header");
  line_.clear();
  bool first = true;
  for (double v : values) {
    if (!first) line_ += ',';
    first = false;
    line_ += format_double(v);
  }
  line_ += '\n';
  file_.write(line_);
}

void CsvWriter::close() { file_.commit(); }

void write_text_file(const std::string& path, const std::string& text) {
  OutputFile file(path);
  file.write(text);
  file.commit();
}

}  // namespace ehctl::cli
