#pragma once
// Comparisons of numbers, CSV files and whole files for the suite's equality claims.
//
// One tolerance formula everywhere: a and b agree within `tol` when
//     |a - b| <= tol * max(1, |a|, |b|)
// (absolute below 1, relative above). tol = 0 is the exact mode: a == b as doubles.
// A NaN never agrees with anything, itself included, in any mode; an infinity agrees only
// with the same infinity. So a NaN cell is always a failure.
//
// For the "byte-identical" claims use files_identical(), which compares bytes, not values.

#include <gtest/gtest.h>

#include <filesystem>
#include <string_view>

namespace swarm::testing {

/// True when a and b agree within `tol` (formula above; false if either is NaN).
/// Throws std::invalid_argument if tol is negative or not finite.
bool values_agree(double a, double b, double tol);

/// values_agree() as a gtest assertion whose message shows both values (17 digits), their
/// difference and `what` (e.g. "min_pair_distance.value").
::testing::AssertionResult numbers_agree(double a, double b, double tol,
                                         std::string_view what = "");

/// Compares two CSV files cell by cell: the headers must be identical text, the files the
/// same number of rows; every cell is parsed strictly as a number and compared with
/// values_agree(tol). The failure names the first differing row (1 = first data row) and
/// column; success carries the largest difference seen. A cell that is not a number, a
/// missing file or a ragged row is a failure (never an exception).
::testing::AssertionResult csv_files_agree(const std::filesystem::path& a,
                                           const std::filesystem::path& b, double tol);

/// Byte-exact comparison of two files. The failure gives the size of each, and the first
/// differing line (1-based) of both; a missing file is a failure.
::testing::AssertionResult files_identical(const std::filesystem::path& a,
                                           const std::filesystem::path& b);

}  // namespace swarm::testing
