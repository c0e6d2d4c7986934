#pragma once
// Per-test temporary folders inside the build tree: <build>/test-tmp/<Suite>.<Test>[/<sub>].
// Each build tree has its own root (so two worktrees or the asan tree never share one), each
// test its own folder (CTest runs test cases as parallel processes), and nothing is placed in
// a fixed folder of the system temp dir.

#include <filesystem>
#include <string>
#include <string_view>

namespace swarm::testing {

/// The root of the per-test folders: <build tree>/test-tmp (set by CMake).
std::filesystem::path test_tmp_root();

/// "<Suite>.<Test>" of the running gtest test, with '/' (parameterised tests) replaced by
/// '_'. Throws std::logic_error when no test is running.
std::string current_test_name();

/// A fresh, empty folder for the running test. The constructor removes whatever an earlier
/// run left there and creates it; the destructor removes it with everything in it, unless
/// the environment variable SWARM_KEEP_TEST_TMP=1 is set (to look at the files of a failed
/// test). `sub` (a relative name) separates several folders of one test. Throws
/// std::logic_error outside a test or for an absolute / ".."-containing `sub`,
/// std::filesystem::filesystem_error if the folder cannot be made.
class TestDir {
 public:
  explicit TestDir(std::string_view sub = "");
  ~TestDir();
  TestDir(const TestDir&) = delete;
  TestDir& operator=(const TestDir&) = delete;

  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(std::string_view name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

}  // namespace swarm::testing
