#include "tests/support/test_dir.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <stdexcept>
#include <system_error>

namespace swarm::testing {

std::filesystem::path test_tmp_root() { return SWARM_TEST_TMP_ROOT; }

std::string current_test_name() {
  const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
  if (info == nullptr) throw std::logic_error("current_test_name() called outside a test");
  std::string name = std::string(info->test_suite_name()) + "." + info->name();
  std::replace(name.begin(), name.end(), '/', '_');
  return name;
}

namespace {

std::filesystem::path folder_for(std::string_view sub) {
  const std::filesystem::path rel(sub);
  if (rel.is_absolute()) throw std::logic_error("TestDir: sub folder must be relative");
  for (const auto& part : rel) {
    if (part == "..") throw std::logic_error("TestDir: sub folder must not contain ..");
  }
  std::filesystem::path p = test_tmp_root() / current_test_name();
  if (!sub.empty()) p /= rel;
  return p;
}

}  // namespace

TestDir::TestDir(std::string_view sub) : path_(folder_for(sub)) {
  std::filesystem::remove_all(path_);
  std::filesystem::create_directories(path_);
}

TestDir::~TestDir() {
  const char* keep = std::getenv("SWARM_KEEP_TEST_TMP");
  if (keep != nullptr && std::string(keep) == "1") return;
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
  // A sub folder: also remove the test's folder once its last sub folder is gone.
  const std::filesystem::path test_folder =
      test_tmp_root() / *path_.lexically_relative(test_tmp_root()).begin();
  if (test_folder != path_ && std::filesystem::is_empty(test_folder, ec)) {
    std::filesystem::remove(test_folder, ec);
  }
}

}  // namespace swarm::testing
