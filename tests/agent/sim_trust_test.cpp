// SimPin (which participant speaks for the sim) and check_roster (docs/trust.md).
#include "agent/sim_trust.hpp"

#include <gtest/gtest.h>

namespace swarm::middleware {
namespace {

const SenderKey kSim{1};
const SenderKey kStranger{2};

TEST(SimPin, TheFirstScenarioPinsItsWriterAndOnlyItSpeaksForTheRun) {
  SimPin pin;
  EXPECT_FALSE(pin.pinned());
  EXPECT_EQ(pin.check(7, kSim), SimSource::kNotSim);  // nothing before the pin
  EXPECT_EQ(pin.offer_scenario(7, kSim), SimSource::kAccepted);
  EXPECT_TRUE(pin.pinned());
  EXPECT_EQ(pin.sim(), kSim);
  EXPECT_EQ(pin.run_id(), 7u);
  EXPECT_EQ(pin.offer_scenario(7, kSim), SimSource::kAccepted);       // a repeat
  EXPECT_EQ(pin.offer_scenario(7, kStranger), SimSource::kNotSim);    // a forged scenario
  EXPECT_EQ(pin.offer_scenario(8, kStranger), SimSource::kOtherRun);  // another swarm's
  EXPECT_EQ(pin.offer_scenario(8, kSim), SimSource::kOtherRun);       // no re-pinning
  EXPECT_EQ(pin.check(7, kSim), SimSource::kAccepted);
  EXPECT_EQ(pin.check(7, kStranger), SimSource::kNotSim);
  EXPECT_EQ(pin.check(8, kSim), SimSource::kOtherRun);
  EXPECT_EQ(pin.sim(), kSim);
}

// Told the run (swarm run --run-id), an agent ignores other runs' scenarios however early.
TEST(SimPin, AnExpectedRunPinsOnlyItsOwnScenario) {
  SimPin pin(7);
  EXPECT_EQ(pin.offer_scenario(8, kStranger), SimSource::kOtherRun);
  EXPECT_FALSE(pin.pinned());
  EXPECT_EQ(pin.offer_scenario(7, kSim), SimSource::kAccepted);
  EXPECT_EQ(pin.sim(), kSim);
  EXPECT_EQ(pin.offer_scenario(7, kStranger), SimSource::kNotSim);
}

TEST(SimPin, DescribesAParticipantLikeFastDds) {
  SenderKey k{};
  k[0] = 0x01;
  k[1] = 0x0f;
  k[11] = 0xab;
  EXPECT_EQ(describe(k), "01.0f.00.00.00.00.00.00.00.00.00.ab");
}

TEST(CheckRoster, AcceptsOnlyStrictlyIncreasingKnownIdsAtMostN) {
  const std::set<int> known{1, 2, 3};
  EXPECT_EQ(check_roster({}, known), RosterCheck::kOk);
  EXPECT_EQ(check_roster({1, 3}, known), RosterCheck::kOk);
  EXPECT_EQ(check_roster({1, 2, 3}, known), RosterCheck::kOk);
  EXPECT_EQ(check_roster({3, 1}, known), RosterCheck::kNotIncreasing);
  EXPECT_EQ(check_roster({1, 1}, known), RosterCheck::kNotIncreasing);
  EXPECT_EQ(check_roster({1, 9}, known), RosterCheck::kUnknownId);
  EXPECT_EQ(check_roster({-1}, known), RosterCheck::kUnknownId);
  EXPECT_EQ(check_roster({1, 2, 3, 4}, known), RosterCheck::kTooLong);
  EXPECT_EQ(check_roster(std::vector<int>(4'000'000, 1), known), RosterCheck::kTooLong);
  EXPECT_STREQ(to_string(RosterCheck::kNotIncreasing), "roster not strictly increasing");
}

}  // namespace
}  // namespace swarm::middleware
