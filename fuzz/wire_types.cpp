#include "fuzz/wire_types.hpp"

namespace swarm::fuzz {

std::string_view name(WireType t) {
  switch (t) {
    case WireType::kScenarioInfo: return "ScenarioInfo";
    case WireType::kRunStatus: return "RunStatus";
    case WireType::kTickInfo: return "TickInfo";
    case WireType::kUavState: return "UavState";
    case WireType::kTargetDistances: return "TargetDistances";
    case WireType::kPose: return "Pose";
    case WireType::kControl: return "Control";
    case WireType::kAgentStatus: return "AgentStatus";
  }
  return "?";
}

}  // namespace swarm::fuzz
