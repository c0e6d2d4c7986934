// middleware/topic_table: the one topic table is complete and consistent, and docs/protocol.md
// holds exactly its rendering between the topics markers (regenerate with `swarm topics`).
#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "middleware/topic_table.hpp"

namespace swarm::middleware {
namespace {

TEST(TopicTable, EveryTopicOnceWithItsOwnNameAndType) {
  std::set<std::string> names, types;
  for (const TopicSpec& t : kTopics) {
    EXPECT_TRUE(names.insert(t.name).second) << t.name;
    EXPECT_TRUE(types.insert(t.type).second) << t.type;
    EXPECT_EQ(std::string(t.name).rfind("swarm/", 0), 0u) << t.name;
    EXPECT_EQ(std::string(t.type).rfind("swarm::msgs::", 0), 0u) << t.type;
    EXPECT_EQ(&topic_spec(t.id), &t);
    EXPECT_STREQ(topic_name(t.id), t.name);
    EXPECT_STREQ(type_name(t.id), t.type);
  }
  EXPECT_EQ(kNumTopics, 9u);
}

TEST(TopicTable, LockstepIsReliableAndDurableEverywhere) {
  // Every sample of every tick is needed, also by a reader that matched after the write
  // (the protocol's topics; Telemetry is for monitors, not part of the tick protocol).
  for (const TopicSpec& t : kTopics) {
    if (t.id == TopicId::kTelemetry) continue;
    EXPECT_EQ(t.lockstep.reliability, Reliability::kReliable) << t.name;
    EXPECT_EQ(t.lockstep.durability, Durability::kTransientLocal) << t.name;
    EXPECT_GE(t.lockstep.depth, 1) << t.name;
    EXPECT_GE(t.realtime.depth, 1) << t.name;
  }
}

TEST(TopicTable, DeathDetectionAndAddressing) {
  // The leases the processes rely on: the sim's TickInfo, each agent's Control and status.
  std::set<TopicId> leased;
  for (const TopicSpec& t : kTopics) {
    if (t.liveliness) leased.insert(t.id);
    EXPECT_FALSE(t.per_uav_topic && t.partitioned) << t.name;
  }
  EXPECT_EQ(leased, (std::set<TopicId>{TopicId::kTickInfo, TopicId::kControl,
                                       TopicId::kAgentStatus}));
  EXPECT_TRUE(topic_spec(TopicId::kUavState).per_uav_topic);
  EXPECT_TRUE(topic_spec(TopicId::kPose).partitioned);
  // Realtime: only the newest state, row and pose matter.
  for (TopicId id : {TopicId::kUavState, TopicId::kTargetDistances, TopicId::kPose}) {
    EXPECT_EQ(topic_spec(id).realtime.reliability, Reliability::kBestEffort) << topic_name(id);
    EXPECT_EQ(topic_spec(id).realtime.depth, 1) << topic_name(id);
  }
}

TEST(TopicTable, TelemetryIsNewestOnlyBestEffortInBothModes) {
  // A monitor never holds up the sim (no acknowledgements, nothing kept for late joiners).
  const TopicSpec& t = topic_spec(TopicId::kTelemetry);
  EXPECT_EQ(t.id, kTopics[kNumTopics - 1].id);
  for (RunMode mode : {RunMode::kLockstep, RunMode::kRealtime}) {
    EXPECT_EQ(t.qos(mode).reliability, Reliability::kBestEffort);
    EXPECT_EQ(t.qos(mode).durability, Durability::kVolatile);
    EXPECT_EQ(t.qos(mode).depth, 1);
  }
  EXPECT_FALSE(t.keyed);
  EXPECT_FALSE(t.liveliness);
}

TEST(TopicTable, MarkdownHasOneRowPerTopic) {
  const std::string md = topic_table_markdown();
  ASSERT_FALSE(md.empty());
  EXPECT_EQ(md.back(), '\n');
  std::istringstream in(md);
  std::string line;
  int rows = 0;
  while (std::getline(in, line)) ++rows;
  EXPECT_EQ(rows, 2 + static_cast<int>(kNumTopics));  // header, separator, topics
  for (const TopicSpec& t : kTopics) {
    EXPECT_NE(md.find(std::string("`") + t.name), std::string::npos) << t.name;
  }
  EXPECT_NE(md.find("`swarm/uav_state/<id>`"), std::string::npos);
}

TEST(TopicTable, ProtocolDocHoldsTheRenderedTable) {
  std::ifstream in(SWARM_PROTOCOL_MD);
  ASSERT_TRUE(in) << "cannot read " << SWARM_PROTOCOL_MD;
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string doc = buffer.str();
  const std::string begin = "<!-- topics:begin -->\n";
  const std::string end = "<!-- topics:end -->";
  const auto b = doc.find(begin);
  ASSERT_NE(b, std::string::npos) << SWARM_PROTOCOL_MD << " has no " << begin;
  const auto e = doc.find(end, b);
  ASSERT_NE(e, std::string::npos) << SWARM_PROTOCOL_MD << " has no " << end;
  EXPECT_EQ(doc.find(begin, b + 1), std::string::npos) << "two begin markers";
  EXPECT_EQ(doc.substr(b + begin.size(), e - b - begin.size()), topic_table_markdown())
      << SWARM_PROTOCOL_MD << " is out of date: replace the table between the markers with "
      << "the output of `swarm topics`";
}

}  // namespace
}  // namespace swarm::middleware
