#include "tests/support/csv.hpp"

#include <charconv>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <system_error>

namespace swarm::testing {

namespace {

std::vector<std::string> split(std::string_view line) {
  std::vector<std::string> cells;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    cells.emplace_back(line.substr(start, comma == std::string_view::npos ? comma : comma - start));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return cells;
}

template <typename T>
T parse_whole(std::string_view cell, const char* what) {
  T value{};
  const char* end = cell.data() + cell.size();
  const auto [ptr, ec] = std::from_chars(cell.data(), end, value);
  if (cell.empty() || ec != std::errc() || ptr != end) {
    throw std::invalid_argument(std::string("not ") + what + ": \"" + std::string(cell) + "\"");
  }
  return value;
}

}  // namespace

double parse_double(std::string_view cell) { return parse_whole<double>(cell, "a number"); }

std::size_t CsvTable::column(std::string_view name) const {
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (header[i] == name) return i;
  }
  throw std::out_of_range("no column \"" + std::string(name) + "\"");
}

double CsvTable::number(std::size_t row, std::size_t col) const {
  const std::string& cell = rows.at(row).at(col);
  try {
    return parse_double(cell);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("row " + std::to_string(row) + " column " + header.at(col) + ": " +
                                e.what());
  }
}

long long CsvTable::integer(std::size_t row, std::size_t col) const {
  const std::string& cell = rows.at(row).at(col);
  try {
    return parse_whole<long long>(cell, "an integer");
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("row " + std::to_string(row) + " column " + header.at(col) + ": " +
                                e.what());
  }
}

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open " + path.string());
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

CsvTable read_csv(const std::filesystem::path& path) {
  const std::string text = read_text(path);
  if (text.empty()) throw std::runtime_error(path.string() + " is empty");
  CsvTable table;
  std::size_t start = 0, line_no = 1;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    std::vector<std::string> cells = split(std::string_view(text).substr(start, end - start));
    if (line_no == 1) {
      table.header = std::move(cells);
    } else {
      if (cells.size() != table.header.size()) {
        throw std::runtime_error(path.string() + " line " + std::to_string(line_no) + ": " +
                                 std::to_string(cells.size()) + " cells, header has " +
                                 std::to_string(table.header.size()));
      }
      table.rows.push_back(std::move(cells));
    }
    start = end + 1;
    ++line_no;
  }
  return table;
}

}  // namespace swarm::testing
