#pragma once
// Reading the comma-separated files the runs write (trajectory.csv): the one CSV reader of
// the test suite. No quoting: a cell is whatever lies between two commas.

#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace swarm::testing {

/// A CSV file: the first line as the header, every further line as a row of cells.
struct CsvTable {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;

  /// Index of the header cell `name`. Throws std::out_of_range naming it if absent.
  std::size_t column(std::string_view name) const;
  /// Cell (row, col) as a double, parsed strictly (the whole cell; "nan" and "inf" are
  /// numbers and give NaN / infinity). Throws std::invalid_argument naming the row, the
  /// column and the text if the cell is not a number; std::out_of_range if outside.
  double number(std::size_t row, std::size_t col) const;
  /// Cell (row, col) as an integer, parsed strictly; throws like number().
  long long integer(std::size_t row, std::size_t col) const;
};

/// Reads a whole file as bytes. Throws std::runtime_error if it cannot be opened.
std::string read_text(const std::filesystem::path& path);

/// Reads `path` as CSV: lines split on '\n' (a final newline ends the last row, it does not
/// start an empty one; "\r" is kept as part of the cell). Throws std::runtime_error if the
/// file is missing or empty, or a row's width differs from the header's (naming the line).
CsvTable read_csv(const std::filesystem::path& path);

/// Parses one cell strictly as a double; throws std::invalid_argument (quoting it) otherwise.
double parse_double(std::string_view cell);

}  // namespace swarm::testing
