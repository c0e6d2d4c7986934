// LinkFilter (MODEL.md §10 at a receiving agent): what one UAV hears of the rows and poses
// the wire brought — the in-process path's tables (sim/linked_tables) sample for sample,
// delay, range and the age rule, and the completeness a decision reports.
#include "agent/link_filter.hpp"

#include <gtest/gtest.h>

#include <random>

#include "common/scenario.hpp"
#include "sim/linked_tables.hpp"

namespace swarm::middleware {
namespace {

DistanceRow row_of(int id, double x = 0.0) {
  DistanceRow r;
  r.uav_id = id;
  r.gamma = {x, 0.0, 20.0};
  r.distances = {1.0};
  return r;
}

NeighbourBody body_of(int id, const Eigen::Vector3d& p) { return NeighbourBody{id, p, p}; }

std::vector<int> ids_of(const std::vector<DistanceRow>& table) {
  std::vector<int> ids;
  for (const DistanceRow& r : table) ids.push_back(r.uav_id);
  return ids;
}

TEST(LinkFilter, IdealLinksGiveTheTickOfEveryone) {
  LinkFilter f(2, LinkParams{}, 10);
  f.note_own_body(0, {0, 0, 20});
  f.offer_row(row_of(1), 0, {5, 0, 20});
  f.offer_row(row_of(3), 0, {9, 0, 20});
  f.begin_tick(0);
  std::vector<DistanceRow> table;
  TableUse use;
  const std::vector<int> roster{1, 2, 3};
  f.table(0, row_of(2), roster, table, use);
  EXPECT_EQ(ids_of(table), (std::vector<int>{1, 2, 3}));  // own row in id order
  EXPECT_TRUE(use.complete);
  EXPECT_EQ(use.rows, 2);
  EXPECT_EQ(use.missing, 0);
  EXPECT_EQ(use.age_sum, 0);
}

TEST(LinkFilter, ADelayedSampleArrivesDelayTicksLaterWithThatAge) {
  LinkParams p;
  p.delay_ticks = 3;
  LinkFilter f(1, p, 10);
  f.note_own_body(0, {0, 0, 20});
  f.offer_row(row_of(2), 0, {1, 0, 20});
  f.offer_pose(body_of(2, {1, 0, 20}), 0);
  std::vector<DistanceRow> table;
  std::vector<NeighbourBody> near;
  TableUse use;
  const std::vector<int> roster{1, 2};
  for (std::int64_t k = 0; k < 3; ++k) {
    f.begin_tick(k);
    f.table(k, row_of(1), roster, table, use);
    EXPECT_EQ(ids_of(table), std::vector<int>{1}) << "tick " << k;
    EXPECT_FALSE(use.complete);
    EXPECT_EQ(use.missing, 1);
  }
  f.begin_tick(3);
  f.table(3, row_of(1), roster, table, use);
  f.neighbours(3, near);
  EXPECT_EQ(ids_of(table), (std::vector<int>{1, 2}));
  EXPECT_EQ(use.age_sum, 3);
  EXPECT_EQ(use.age_max, 3);
  ASSERT_EQ(near.size(), 1u);
  EXPECT_EQ(near[0].id, 2);
}

TEST(LinkFilter, AUavOutOfRangeIsNeverHeardAndAStaleOneLeavesAfterTheAgeLimit) {
  LinkParams p;
  p.range_m = 100.0;
  LinkFilter f(1, p, 2);
  f.note_own_body(0, {0, 0, 20});
  f.offer_row(row_of(2), 0, {100, 0, 20});  // exactly at the range: heard
  f.offer_row(row_of(3), 0, {100.001, 0, 20});
  f.begin_tick(0);
  std::vector<DistanceRow> table;
  TableUse use;
  const std::vector<int> roster{1, 2, 3};
  f.table(0, row_of(1), roster, table, use);
  EXPECT_EQ(ids_of(table), (std::vector<int>{1, 2}));
  EXPECT_EQ(use.missing, 1);
  // UAV 2 leaves: its last row is used while the age rule admits it (A = 2), then it is out.
  const std::vector<int> without_2{1, 3};
  f.begin_tick(2);
  f.table(2, row_of(1), without_2, table, use);
  EXPECT_EQ(ids_of(table), (std::vector<int>{1, 2}));
  EXPECT_FALSE(use.complete);  // a row of a UAV that is not in the swarm
  f.begin_tick(3);
  f.table(3, row_of(1), without_2, table, use);
  EXPECT_EQ(ids_of(table), std::vector<int>{1});
}

TEST(LinkFilter, RepeatedAndOlderOffersChangeNothing) {
  LinkParams p;
  p.delay_ticks = 1;
  LinkFilter f(1, p, 10);
  f.note_own_body(5, {0, 0, 20});
  f.offer_row(row_of(2, 5.0), 5, {1, 0, 20});
  f.offer_row(row_of(2, 9.0), 5, {1, 0, 20});  // same tick again: ignored
  f.offer_row(row_of(2, 4.0), 4, {1, 0, 20});  // older: ignored
  EXPECT_EQ(f.last_offered_row(2), 5);
  EXPECT_EQ(f.last_offered_row(3), -1);
  f.begin_tick(6);
  std::vector<DistanceRow> table;
  TableUse use;
  const std::vector<int> roster{1, 2};
  f.table(6, row_of(1), roster, table, use);
  ASSERT_EQ(table.size(), 2u);
  EXPECT_EQ(table[1].gamma.x(), 5.0);
  EXPECT_EQ(use.age_sum, 1);
}

// Five UAVs on random walks, lossy, delayed, ranged links; UAV 5 leaves at tick 60. Each
// agent's filter, fed what its agent would be offered, holds at every tick what the
// in-process LinkedTables give that UAV: the same senders, sent at the same ticks.
TEST(LinkFilter, EqualsTheInProcessTablesTickByTick) {
  Scenario s = load_scenario("range_split");
  s.uavs.push_back(s.uavs.back());
  s.uavs.back().id = 5;
  s.links = LinkParams{0.3, 2, 60.0, 77};
  s.params.row_age_limit = 0.05;  // 5 ticks
  LinkedTables reference(s);
  const std::size_t n = s.uavs.size();
  std::vector<LinkFilter> filters;
  for (const UavSpec& u : s.uavs) filters.emplace_back(u.id, *s.links, reference.age_limit());

  std::mt19937 rng(4);
  std::normal_distribution<double> step(0.0, 4.0);
  std::vector<Eigen::Vector3d> p(n);
  for (std::size_t i = 0; i < n; ++i) p[i] = {10.0 * static_cast<double>(i), 0.0, 20.0};
  std::int64_t compared = 0, heard_partly = 0;
  for (std::int64_t k = 0; k < 200; ++k) {
    for (auto& q : p) q += Eigen::Vector3d(step(rng), step(rng), 0.0);
    std::vector<char> active(n, 1);
    if (k >= 60) active[4] = 0;
    std::vector<int> roster;
    std::vector<DistanceReport> rows;
    std::vector<NeighbourBody> poses;
    std::vector<std::size_t> senders;
    for (std::size_t i = 0; i < n; ++i) {
      if (!active[i]) continue;
      roster.push_back(s.uavs[i].id);
      rows.push_back(DistanceReport{s.uavs[i].id, true, {1.0}});
      poses.push_back(body_of(s.uavs[i].id, p[i]));
      senders.push_back(i);
    }
    reference.exchange(k, p, active, rows, poses, senders);
    for (std::size_t r = 0; r < n; ++r) {
      if (!active[r]) continue;
      LinkFilter& f = filters[r];
      f.note_own_body(k, p[r]);
      for (std::size_t b = 0; b < senders.size(); ++b) {
        if (senders[b] == r) continue;
        f.offer_row(row_of(s.uavs[senders[b]].id), k, p[senders[b]]);
        f.offer_pose(poses[b], k);
      }
      f.begin_tick(k);
      std::vector<DistanceRow> table;
      TableUse use;
      f.table(k, row_of(s.uavs[r].id), roster, table, use);
      std::vector<int> want{s.uavs[r].id};
      std::int64_t ages = 0;
      for (const auto& e : reference.rows(r).entries()) {
        if (!usable(k, e.sent_tick, reference.age_limit())) continue;
        want.push_back(e.sender);
        ages += k - e.sent_tick;
      }
      std::sort(want.begin(), want.end());
      ASSERT_EQ(ids_of(table), want) << "uav " << s.uavs[r].id << " tick " << k;
      ASSERT_EQ(use.age_sum, ages) << "uav " << s.uavs[r].id << " tick " << k;
      std::vector<NeighbourBody> near;
      f.neighbours(k, near);
      std::vector<int> near_ids, want_near;
      for (const NeighbourBody& nb : near) near_ids.push_back(nb.id);
      for (const auto& e : reference.poses(r).entries()) {
        if (usable(k, e.sent_tick, reference.age_limit())) want_near.push_back(e.sender);
      }
      ASSERT_EQ(near_ids, want_near) << "uav " << s.uavs[r].id << " tick " << k;
      ++compared;
      heard_partly += !use.complete;
    }
  }
  EXPECT_EQ(compared, 5 * 60 + 4 * 140);
  EXPECT_GT(heard_partly, 100);  // the links did cut tables: the comparison is not trivial
}

}  // namespace
}  // namespace swarm::middleware
