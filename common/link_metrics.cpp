#include "common/link_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace swarm {

bool has_disagreement(const LinkTick& tick) {
  std::unordered_map<int, int> said;  // uav id -> the target the first agent gave it
  said.reserve(tick.reference.entries.size());
  for (const LinkDecision& d : tick.decisions) {
    for (const Assignment::Entry& e : d.assignment.entries) {
      const auto [it, inserted] = said.emplace(e.uav_id, e.target_index);
      if (!inserted && it->second != e.target_index) return true;
    }
  }
  return false;
}

LinkConflicts find_conflicts(const LinkTick& tick) {
  std::vector<int> flyers(static_cast<std::size_t>(std::max(tick.num_targets, 0)), 0);
  for (const LinkDecision& d : tick.decisions) {
    const int target = d.assignment.target_of(d.uav_id);
    if (target >= 0 && target < tick.num_targets) ++flyers[static_cast<std::size_t>(target)];
  }
  std::vector<char> referenced(flyers.size(), 0);
  for (const Assignment::Entry& e : tick.reference.entries) {
    if (e.target_index >= 0 && e.target_index < tick.num_targets) {
      referenced[static_cast<std::size_t>(e.target_index)] = 1;
    }
  }
  LinkConflicts c;
  for (std::size_t t = 0; t < flyers.size(); ++t) {
    if (flyers[t] >= 2) ++c.shared;
    if (flyers[t] == 0 && referenced[t]) ++c.unserved;
  }
  return c;
}

void TableAges::add(bool complete, std::int64_t rows_used, std::int64_t ages, std::int64_t largest) {
  ++decisions;
  if (!complete) ++incomplete;
  rows += rows_used;
  age_sum += ages;
  age_max = std::max(age_max, largest);
}

void TableAges::write(nlohmann::json& out) const {
  using nlohmann::json;
  out["decisions"] = decisions;
  out["incomplete_table_decisions"] = incomplete;
  out["row_age"] = {
      {"rows", rows},
      {"mean_ticks", rows ? json(static_cast<double>(age_sum) / static_cast<double>(rows)) : json(nullptr)},
      {"max_ticks", age_max}};
}

LinkMetrics::LinkMetrics(const LinkParams& params, std::int64_t age_limit, double dt)
    : params_(params), age_limit_(age_limit), dt_(dt) {}

void LinkMetrics::observe(const LinkTick& tick) {
  bool off_reference = false;
  for (const LinkDecision& d : tick.decisions) {
    ages_.add(d.complete, d.rows_used, d.age_sum, d.age_max);
    if (d.assignment.target_of(d.uav_id) != tick.reference.target_of(d.uav_id)) {
      off_reference = true;
    }
    std::vector<int> ids;
    ids.reserve(d.assignment.entries.size());
    for (const Assignment::Entry& e : d.assignment.entries) ids.push_back(e.uav_id);
    // A UAV's last decision stands (realtime: its control of the last tick may be late).
    final_tables_[d.uav_id] = std::move(ids);
  }
  const bool disagree = has_disagreement(tick);
  const LinkConflicts c = find_conflicts(tick);
  if (disagree) ++disagreement_ticks_;
  if (c.shared > 0) ++shared_ticks_;
  if (c.unserved > 0) ++unserved_ticks_;
  if (c.shared > 0 || c.unserved > 0) ++conflict_ticks_;
  if (off_reference) ++off_reference_ticks_;
  if (disagree || c.shared > 0 || c.unserved > 0) last_unsettled_k_ = tick.k;
  last_k_ = tick.k;
  ++ticks_;
}

nlohmann::json LinkMetrics::summary() const {
  using nlohmann::json;
  json out;
  out["loss"] = params_.loss;
  out["delay_ticks"] = params_.delay_ticks;
  out["range_m"] = std::isinf(params_.range_m) ? json(nullptr) : json(params_.range_m);
  out["seed"] = params_.seed;
  out["age_limit_ticks"] = age_limit_;
  ages_.write(out);
  out["disagreement_ticks"] = disagreement_ticks_;
  out["conflict_ticks"] = conflict_ticks_;
  out["shared_target_ticks"] = shared_ticks_;
  out["unserved_target_ticks"] = unserved_ticks_;
  out["off_reference_ticks"] = off_reference_ticks_;
  // Settled: from this tick to the end, no disagreement and no conflict (null if the last
  // tick had one, or nothing was observed).
  if (last_k_ >= 0 && last_unsettled_k_ < last_k_) {
    out["settled_t"] = static_cast<double>(last_unsettled_k_ + 1) * dt_;
  } else {
    out["settled_t"] = nullptr;
  }
  json tables = json::array();
  for (const auto& [id, ids] : final_tables_) tables.push_back({{"uav", id}, {"table", ids}});
  out["final_tables"] = tables;
  return out;
}

}  // namespace swarm
