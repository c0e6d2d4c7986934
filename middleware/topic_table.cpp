#include "middleware/topic_table.hpp"

namespace swarm::middleware {

namespace {

std::string mode_cell(const TopicSpec& t, RunMode mode) {
  const ModeQos& q = t.qos(mode);
  std::string s = q.reliability == Reliability::kReliable ? "reliable" : "best-effort";
  s += q.durability == Durability::kTransientLocal ? ", transient-local" : ", volatile";
  s += ", depth " + std::to_string(q.depth) + (t.keyed ? " per UAV" : "");
  return s;
}

std::string addressing_cell(const TopicSpec& t) {
  if (t.per_uav_topic) return "one topic per UAV";
  if (t.partitioned) {
    return std::string("reader in partition `") + kPosePartitionPrefix +
           "<id>`, writer in its recipients'";
  }
  return "-";
}

}  // namespace

std::string topic_table_markdown() {
  std::string md =
      "| topic | type | from → to | lockstep | realtime | liveliness | addressing | why |\n"
      "|---|---|---|---|---|---|---|---|\n";
  for (const TopicSpec& t : kTopics) {
    const std::string name = std::string(t.name) + (t.per_uav_topic ? "/<id>" : "");
    const std::string type = std::string(t.type).substr(std::string("swarm::msgs::").size());
    md += "| `" + name + "` | " + type + " | " + t.from + " → " + t.to + " | " +
          mode_cell(t, RunMode::kLockstep) + " | " + mode_cell(t, RunMode::kRealtime) + " | " +
          (t.liveliness ? "lease L" : "-") + " | " + addressing_cell(t) + " | " + t.why + " |\n";
  }
  return md;
}

}  // namespace swarm::middleware
