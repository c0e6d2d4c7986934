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

/// A loopback-only participant profile named `profile_name` (UDPv4 on 127.0.0.1, builtin
/// transports off, metatraffic and initial peers on 127.0.0.1), as a whole XML file.
inline std::string loopback_profile(const std::string& profile_name) {
  return xml_profiles(R"(
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>swarm_test_lo_udp</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList><address>127.0.0.1</address></interfaceWhiteList>
        <maxInitialPeersRange>16</maxInitialPeersRange>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name=")" + profile_name + R"(">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports><transport_id>swarm_test_lo_udp</transport_id></userTransports>
        <builtin>
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </initialPeersList>
        </builtin>
      </rtps>
    </participant>)");
}

}  // namespace swarm::middleware::test_support
