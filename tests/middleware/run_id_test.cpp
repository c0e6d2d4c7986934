// Run ids: what --run-id accepts, how the launchers spell a fresh one (middleware/run_id.hpp).
#include "middleware/run_id.hpp"

#include <gtest/gtest.h>

#include <set>

namespace {

using swarm::middleware::format_run_id;
using swarm::middleware::parse_run_id;
using swarm::middleware::random_run_id;

TEST(RunId, IsOneToSixteenHexDigitsNotZero) {
  EXPECT_EQ(parse_run_id("5eed0f7e57"), 0x5eed0f7e57u);
  EXPECT_EQ(parse_run_id("FFFFFFFFFFFFFFFF"), 0xffffffffffffffffu);
  EXPECT_EQ(parse_run_id("1"), 1u);
  for (const char* bad : {"", "0", "000", "12345678901234567", "0x12", "12g", "-1", " 1"}) {
    EXPECT_EQ(parse_run_id(bad), std::nullopt) << bad;
  }
}

TEST(RunId, FormatIsTheInverseOfParse) {
  for (std::uint64_t id : {1ull, 0xaull, 0x5eed0f7e57ull, 0xffffffffffffffffull}) {
    EXPECT_EQ(parse_run_id(format_run_id(id)), id) << id;
  }
  EXPECT_EQ(format_run_id(0xABCull), "abc");
}

TEST(RunId, AFreshOneIsValidOddAndNotRepeated) {
  std::set<std::string> seen;
  for (int i = 0; i < 64; ++i) {
    const std::string id = random_run_id();
    const auto v = parse_run_id(id);
    ASSERT_TRUE(v.has_value()) << id;
    EXPECT_EQ(*v % 2, 1u) << id;
    seen.insert(id);
  }
  EXPECT_EQ(seen.size(), 64u);  // 64 draws of 63 random bits
}

}  // namespace
