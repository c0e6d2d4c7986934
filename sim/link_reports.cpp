#include "sim/link_reports.hpp"

#include <algorithm>

namespace swarm {

LinkDecision to_decision(const ReportedTable& r, std::span<const int> active_ids) {
  LinkDecision d;
  d.uav_id = r.uav_id;
  d.rows_used = std::max<std::int64_t>(0, r.rows);
  d.age_sum = std::max<std::int64_t>(0, r.age_sum);
  d.age_max = std::max<std::int64_t>(0, r.age_max);
  if (r.assignment.entries.empty()) {
    d.assignment.entries.push_back({r.uav_id, r.assigned_target});
    d.complete = r.missing <= 0;
    return d;
  }
  d.assignment = r.assignment;
  d.complete = std::equal(d.assignment.entries.begin(), d.assignment.entries.end(), active_ids.begin(),
                          active_ids.end(),
                          [](const Assignment::Entry& e, int id) { return e.uav_id == id; });
  return d;
}

}  // namespace swarm
