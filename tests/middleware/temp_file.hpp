#pragma once
// Test helpers of tests/middleware: a temporary file and a Fast DDS XML profiles document.
#include <filesystem>
#include <fstream>
#include <string>

#include "tests/support/test_dir.hpp"

namespace swarm::middleware::test_support {

/// A file `name` in the running test's own folder (swarm::testing::TestDir <build>/test-tmp/
/// <Suite>.<Test>/<name>, one sub-folder per file), removed with its folder at scope exit.
class TempFile {
 public:
  TempFile(const std::string& name, const std::string& text)
      : dir_(name + ".d"), path_(dir_ / name) {
    std::ofstream(path_) << text;
  }
  std::string path() const { return path_.string(); }

 private:
  swarm::testing::TestDir dir_;
  std::filesystem::path path_;
};

inline std::string xml_profiles(const std::string& body) {
  return R"(<?xml version="1.0" encoding="UTF-8" ?>
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
)" + body + R"(
  </profiles>
</dds>
)";
}

}  // namespace swarm::middleware::test_support
