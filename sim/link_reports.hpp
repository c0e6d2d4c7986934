#pragma once
// What the sim makes of the tables the agents report with their Controls under emulated links
// (MODEL.md §10.4) — pure logic, no DDS. Each applied Control becomes one LinkDecision of the
// tick's LinkTick, the object summary.json "links" is computed from (common/link_metrics), as
// the in-process path builds it from its own tables.

#include <cstdint>
#include <span>

#include "allocator/assignment.hpp"
#include "common/link_metrics.hpp"

namespace swarm {

/// One agent's report of the table it decided tick k on (a Control's table fields).
struct ReportedTable {
  int uav_id = 0;
  int assigned_target = kCentroid;
  Assignment assignment;  ///< that table's assignment (well formed: sim/control_check); may be empty
  std::int64_t rows = 0, missing = 0, age_sum = 0, age_max = 0;  ///< as reported
};

/// The decision: its assignment (empty: the agent's own entry alone — a policy that does not
/// report its table), complete iff that table holds exactly `active_ids` (increasing; for an
/// empty assignment: iff it reported no missing member), the row counts (negative ones as 0).
LinkDecision to_decision(const ReportedTable& r, std::span<const int> active_ids);

}  // namespace swarm
