#include "agent/pose_recipients.hpp"

#include <stdexcept>

namespace swarm::middleware {

PoseRecipients::PoseRecipients(std::int64_t hold_ticks) : hold_ticks_(hold_ticks) {
  if (hold_ticks < 0) throw std::invalid_argument("PoseRecipients: hold_ticks must be >= 0");
}

std::optional<std::vector<int>> PoseRecipients::update(std::int64_t tick,
                                                       std::span<const int> peers) {
  bool changed = false;
  for (int id : peers) {
    auto [it, inserted] = last_needed_.try_emplace(id, tick);
    if (inserted) {
      changed = true;
    } else {
      it->second = tick;
    }
  }
  for (auto it = last_needed_.begin(); it != last_needed_.end();) {
    if (tick - it->second > hold_ticks_) {
      it = last_needed_.erase(it);
      changed = true;
    } else {
      ++it;
    }
  }
  if (!changed) return std::nullopt;
  ++changes_;
  return recipients();
}

std::vector<int> PoseRecipients::recipients() const {
  std::vector<int> ids;
  ids.reserve(last_needed_.size());
  for (const auto& [id, tick] : last_needed_) ids.push_back(id);
  return ids;
}

}  // namespace swarm::middleware
