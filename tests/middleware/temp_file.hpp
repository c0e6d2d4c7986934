#pragma once
// Test helpers of tests/middleware: a temporary file and a Fast DDS XML profiles document.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace swarm::middleware::test_support {

/// A file in the test's temporary directory, removed at scope exit.
class TempFile {
 public:
  TempFile(const std::string& name, const std::string& text)
      : path_(std::filesystem::temp_directory_path() /
              ("swarm_participant_test_" + std::to_string(getpid()) + "_" + name)) {
    std::ofstream(path_) << text;
  }
  ~TempFile() {
    std::error_code ec;
    std::filesystem::remove(path_, ec);
  }
  std::string path() const { return path_.string(); }

 private:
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
