#include "allocator/sparse_table.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <iomanip>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace swarm {

namespace {

[[noreturn]] void fail(const char* who, const std::string& what) {
  throw std::invalid_argument(std::string(who) + ": " + what);
}

std::string format_double(double x) {
  std::ostringstream os;
  os << std::setprecision(17) << x;
  return os.str();
}

bool sound_distance(double d) { return std::isfinite(d) && d >= 0.0; }

void check_method(AssignmentMethod method, const char* who) {
  if (method != AssignmentMethod::kGreedy && method != AssignmentMethod::kOptimal)
    fail(who, "invalid AssignmentMethod value " + std::to_string(static_cast<int>(method)));
}

// The checks of assign_greedy (allocator/assignment.hpp); returns the inside rows.
std::vector<const DistanceReport*> validated_inside(std::span<const DistanceReport> table,
                                                    int num_targets, const char* who) {
  if (num_targets < 0)
    fail(who, "num_targets is " + std::to_string(num_targets) + ", must be >= 0");
  std::vector<int> ids;
  ids.reserve(table.size());
  for (const DistanceReport& r : table) ids.push_back(r.uav_id);
  std::sort(ids.begin(), ids.end());
  const auto dup = std::adjacent_find(ids.begin(), ids.end());
  if (dup != ids.end())
    fail(who, "duplicate uav_id " + std::to_string(*dup) + " in the distance table");
  std::vector<const DistanceReport*> inside;
  for (const DistanceReport& r : table) {
    if (r.distances.size() != static_cast<std::size_t>(num_targets)) {
      fail(who, "uav_id " + std::to_string(r.uav_id) + " reports " +
                    std::to_string(r.distances.size()) +
                    " distances, expected num_targets = " + std::to_string(num_targets));
    }
    if (!r.inside_area) continue;
    for (std::size_t t = 0; t < r.distances.size(); ++t) {
      if (!sound_distance(r.distances[t])) {
        fail(who, "uav_id " + std::to_string(r.uav_id) + " (inside D) has distance " +
                      format_double(r.distances[t]) + " to target index " + std::to_string(t) +
                      "; must be finite and >= 0");
      }
    }
    inside.push_back(&r);
  }
  return inside;
}

// (distances[j], uav_id) < for target j: assign_greedy's order.
struct KeyLess {
  std::size_t j;
  bool operator()(const DistanceReport* a, const DistanceReport* b) const {
    if (a->distances[j] != b->distances[j]) return a->distances[j] < b->distances[j];
    return a->uav_id < b->uav_id;
  }
};

}  // namespace

std::vector<int> relevant_rows(std::span<const DistanceReport> table, int num_targets,
                               AssignmentMethod method) {
  check_method(method, "relevant_rows");
  std::vector<const DistanceReport*> inside = validated_inside(table, num_targets, "relevant_rows");
  std::vector<int> ids;
  if (method == AssignmentMethod::kOptimal) {
    for (const DistanceReport& r : table) ids.push_back(r.uav_id);
  } else if (num_targets > 0) {
    const auto m = static_cast<std::size_t>(num_targets);
    if (inside.size() <= m) {
      for (const DistanceReport* r : inside) ids.push_back(r->uav_id);
    } else {
      for (std::size_t j = 0; j < m; ++j) {
        // The M smallest keys for j land in [begin, begin + M), in some order.
        std::nth_element(inside.begin(), inside.begin() + static_cast<std::ptrdiff_t>(m - 1),
                         inside.end(), KeyLess{j});
        for (std::size_t k = 0; k < m; ++k) ids.push_back(inside[k]->uav_id);
      }
    }
  }
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  return ids;
}

Assignment assign_greedy_published(std::span<const DistanceReport> published,
                                   std::span<const int> roster, int num_targets) {
  const Assignment sparse = assign_greedy(published, num_targets);
  std::vector<int> ids(roster.begin(), roster.end());
  std::sort(ids.begin(), ids.end());
  const auto dup = std::adjacent_find(ids.begin(), ids.end());
  if (dup != ids.end())
    fail("assign_greedy_published", "duplicate uav_id " + std::to_string(*dup) + " in the roster");
  for (const Assignment::Entry& e : sparse.entries) {
    if (!std::binary_search(ids.begin(), ids.end(), e.uav_id))
      fail("assign_greedy_published",
           "published uav_id " + std::to_string(e.uav_id) + " is not in the roster");
  }
  Assignment full;
  full.entries.reserve(ids.size());
  for (int id : ids) full.entries.push_back({id, sparse.target_of(id)});
  return full;
}

PublicationRule::PublicationRule(int num_targets, bool publish_everyone)
    : num_targets_(num_targets), publish_everyone_(publish_everyone) {}

PublicationRule PublicationRule::publish_all(int num_targets, AssignmentMethod method) {
  check_method(method, "PublicationRule::publish_all");
  if (num_targets < 0)
    fail("PublicationRule::publish_all",
         "num_targets is " + std::to_string(num_targets) + ", must be >= 0");
  return PublicationRule(num_targets, true);
}

PublicationRule::PublicationRule(std::span<const DistanceReport> predicted, int num_targets,
                                 AssignmentMethod method, double margin)
    : num_targets_(num_targets), margin_(margin) {
  const char* who = "PublicationRule";
  check_method(method, who);
  if (!std::isfinite(margin) || margin < 0.0)
    fail(who, "margin is " + format_double(margin) + ", must be finite and >= 0");
  std::vector<const DistanceReport*> inside = validated_inside(predicted, num_targets, who);
  publish_everyone_ = method == AssignmentMethod::kOptimal;
  const auto m = static_cast<std::size_t>(num_targets);
  bounded_ = !publish_everyone_ && inside.size() >= m;
  if (!bounded_ || m == 0) return;
  tau_.resize(m);
  for (std::size_t j = 0; j < m; ++j) {
    const auto mth = inside.begin() + static_cast<std::ptrdiff_t>(m - 1);
    std::nth_element(inside.begin(), mth, inside.end(), KeyLess{j});
    tau_[j] = Key{(*mth)->distances[j], (*mth)->uav_id};
  }
}

bool PublicationRule::must_publish(const DistanceReport& own, bool joining) const {
  if (own.distances.size() != static_cast<std::size_t>(num_targets_)) {
    fail("PublicationRule::must_publish",
         "uav_id " + std::to_string(own.uav_id) + " reports " +
             std::to_string(own.distances.size()) +
             " distances, expected num_targets = " + std::to_string(num_targets_));
  }
  if (publish_everyone_ || joining) return true;
  if (!own.inside_area) return false;  // greedy sends it to the centroid whatever its row says
  if (!std::all_of(own.distances.begin(), own.distances.end(), sound_distance)) return true;
  if (!bounded_) return true;
  for (std::size_t j = 0; j < tau_.size(); ++j) {
    const double d = own.distances[j];
    const Key& tau = tau_[j];
    if (margin_ == 0.0) {
      if (d < tau.distance || (d == tau.distance && own.uav_id <= tau.uav_id)) return true;
    } else if (d <= tau.distance + 2.0 * margin_) {
      return true;
    }
  }
  return false;
}

std::vector<int> publishers(const PublicationRule& rule, std::span<const DistanceReport> table,
                            std::span<const int> joining) {
  std::vector<int> all;
  all.reserve(table.size());
  for (const DistanceReport& r : table) all.push_back(r.uav_id);
  std::sort(all.begin(), all.end());
  const auto dup = std::adjacent_find(all.begin(), all.end());
  if (dup != all.end())
    fail("publishers", "duplicate uav_id " + std::to_string(*dup) + " in the distance table");
  std::vector<int> join(joining.begin(), joining.end());
  std::sort(join.begin(), join.end());
  std::vector<int> ids;
  for (const DistanceReport& r : table)
    if (rule.must_publish(r, std::binary_search(join.begin(), join.end(), r.uav_id)))
      ids.push_back(r.uav_id);
  std::sort(ids.begin(), ids.end());
  return ids;
}

}  // namespace swarm
