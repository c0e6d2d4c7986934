#include "tests/support/compare.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

#include "tests/support/csv.hpp"

namespace swarm::testing {

bool values_agree(double a, double b, double tol) {
  if (!(tol >= 0.0) || !std::isfinite(tol)) {
    throw std::invalid_argument("tolerance must be finite and >= 0");
  }
  if (std::isnan(a) || std::isnan(b)) return false;
  if (a == b) return true;  // also equal infinities
  if (std::isinf(a) || std::isinf(b)) return false;
  return std::abs(a - b) <= tol * std::max({1.0, std::abs(a), std::abs(b)});
}

::testing::AssertionResult numbers_agree(double a, double b, double tol, std::string_view what) {
  if (values_agree(a, b, tol)) return ::testing::AssertionSuccess();
  std::ostringstream msg;
  msg << std::setprecision(17);
  if (!what.empty()) msg << what << ": ";
  msg << a << " vs " << b << " (difference " << (a - b) << ", tolerance " << tol << ")";
  return ::testing::AssertionFailure() << msg.str();
}

::testing::AssertionResult csv_files_agree(const std::filesystem::path& a,
                                           const std::filesystem::path& b, double tol) {
  CsvTable ta, tb;
  try {
    ta = read_csv(a);
    tb = read_csv(b);
  } catch (const std::exception& e) {
    return ::testing::AssertionFailure() << e.what();
  }
  if (ta.header != tb.header) return ::testing::AssertionFailure() << "headers differ";
  if (ta.rows.size() != tb.rows.size()) {
    return ::testing::AssertionFailure()
           << "row counts differ: " << ta.rows.size() << " vs " << tb.rows.size();
  }
  double worst = 0.0;
  for (std::size_t i = 0; i < ta.rows.size(); ++i) {
    for (std::size_t j = 0; j < ta.header.size(); ++j) {
      double x = 0.0, y = 0.0;
      try {
        x = ta.number(i, j);
        y = tb.number(i, j);
      } catch (const std::exception& e) {
        return ::testing::AssertionFailure() << "row " << i + 1 << ": " << e.what();
      }
      const auto cell =
          numbers_agree(x, y, tol, "row " + std::to_string(i + 1) + " column " + ta.header[j]);
      if (!cell) return cell;
      if (x != y) worst = std::max(worst, std::abs(x - y));
    }
  }
  return ::testing::AssertionSuccess() << "largest difference " << worst;
}

namespace {

// Line `n` (1-based) of `text` and the number of the line holding byte `offset`.
std::size_t line_of(const std::string& text, std::size_t offset) {
  return 1 + static_cast<std::size_t>(std::count(
                 text.begin(), text.begin() + static_cast<std::ptrdiff_t>(offset), '\n'));
}

std::string line_text(const std::string& text, std::size_t n) {
  std::size_t start = 0;
  for (std::size_t k = 1; k < n && start != std::string::npos; ++k) {
    start = text.find('\n', start);
    if (start != std::string::npos) ++start;
  }
  if (start == std::string::npos || start > text.size()) return "<none>";
  const std::size_t end = text.find('\n', start);
  return text.substr(start, end == std::string::npos ? std::string::npos : end - start);
}

}  // namespace

::testing::AssertionResult files_identical(const std::filesystem::path& a,
                                           const std::filesystem::path& b) {
  std::string ta, tb;
  try {
    ta = read_text(a);
    tb = read_text(b);
  } catch (const std::exception& e) {
    return ::testing::AssertionFailure() << e.what();
  }
  if (ta == tb) return ::testing::AssertionSuccess() << ta.size() << " identical bytes";
  const auto [ia, ib] = std::mismatch(ta.begin(), ta.end(), tb.begin(), tb.end());
  const std::size_t at = static_cast<std::size_t>(ia - ta.begin());
  (void)ib;
  const std::size_t line = line_of(ta, at);
  return ::testing::AssertionFailure()
         << a << " (" << ta.size() << " bytes) and " << b << " (" << tb.size()
         << " bytes) differ from byte " << at << ", line " << line << ":\n  " << line_text(ta, line)
         << "\n  " << line_text(tb, line);
}

}  // namespace swarm::testing
