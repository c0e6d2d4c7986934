// libFuzzer target: every wire type of idl/swarm_msgs.idl through the generated
// deserialisation, then through the checks the agent and the sim apply to a sample they take.
// Input: byte 0 = the type (fuzz/wire_types.hpp, WireType), byte 1 = the header mode
// (HeaderMode: the bytes as they are, or behind a valid little- or big-endian CDR
// encapsulation), the rest = the payload.
// Contract checked: deserialize() returns true or false and throws nothing (a DataReader
// calls it when a sample is taken, in the process's listener); a sample it accepts
// serialises back to bytes that deserialise to a sample that serialises identically; getKey
// works on it; the validation then refuses or accepts it without crashing (what it runs:
// validate() below; docs/fuzzing.md lists what is not reachable as a pure function yet).

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <type_traits>
#include <vector>


#include "agent/inbox.hpp"
#include "common/scenario.hpp"
#include "fuzz/wire_types.hpp"
#include "middleware/conversions.hpp"
#include "middleware/guarded_type.hpp"

namespace {

using namespace swarm::msgs;
using swarm::fuzz::HeaderMode;
using swarm::fuzz::WireType;
namespace mw = swarm::middleware;

// The agent's pure checks (agent/inbox.hpp), as SwarmAgent configures them for a run of
// four UAVs (ids 1..4) and four targets, seen by the agent of UAV 1: lockstep and realtime.
mw::Inbox make_inbox(bool lockstep) {
  return mw::Inbox(mw::Inbox::Config{1, {1, 2, 3, 4}, 4, lockstep});
}
const mw::SenderKey kOwner{1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12};
const mw::SenderKey kStranger{};

// What SwarmAgent (agent/swarm_agent*.cpp) and SwarmSimApp (sim/swarm_sim_*.cpp) do with a
// taken sample, as far as it is in pure units: the conversion of middleware/conversions.hpp,
// then the Inbox (rows, poses, ticks, READY owners) and the ScenarioInfo parse.
void validate(const ScenarioInfo& s) {
  try {
    (void)mw::from_scenario_info(s);
  } catch (const swarm::ScenarioError&) {
  } catch (const std::invalid_argument&) {
  }  // the documented refusals of an unusable ScenarioInfo
}
void validate(const RunStatus& s) { (void)mw::from_msg(s.phase()); }
void validate(const TickInfo& s) {
  const mw::TickAnnouncement t = mw::from_msg(s);
  for (bool lockstep : {true, false}) {
    mw::Inbox inbox = make_inbox(lockstep);
    if (!t.finished) inbox.announce(t.tick);
  }
}
void validate(const UavState& s) { (void)mw::from_msg(s); }
template <class Sample>
void offer(const Sample& sample) {
  for (bool lockstep : {true, false}) {
    mw::Inbox inbox = make_inbox(lockstep);
    inbox.announce(sample.tick);
    for (const auto& from : {kStranger, kOwner}) {
      if constexpr (std::is_same_v<Sample, mw::RowSample>) {
        (void)inbox.offer_row(sample, from);
      } else {
        (void)inbox.offer_pose(sample, from);
      }
    }
    (void)inbox.set_owner(2, kOwner);
    inbox.begin_tick(sample.tick);
    (void)inbox.row(sample.tick, 2);
    (void)inbox.pose(sample.tick, 2);
  }
}
void validate(const TargetDistances& s) { offer(mw::from_msg(s)); }
void validate(const Pose& s) { offer(mw::from_msg(s)); }
void validate(const Control& s) { (void)mw::from_msg(s); }
void validate(const AgentStatus& s) {
  if (s.state() != AGENT_READY) return;
  for (bool lockstep : {true, false}) {
    mw::Inbox inbox = make_inbox(lockstep);
    (void)inbox.offer_row(mw::RowSample{0, {s.uav_id(), true, Eigen::Vector3d::Zero(), {1.0, 2.0, 3.0, 4.0}}}, kOwner);
    (void)inbox.set_owner(s.uav_id(), kOwner);
  }
}

// Through the type the processes register (middleware/guarded_type.hpp): a malformed
// sample must come back as a refusal (false), never as an exception (docs/fuzzing.md,
// finding 2; reproducers in fuzz/findings/).
template <class PubSub, class T>
bool deserialize(const std::vector<std::uint8_t>& payload, T& sample) {
  return swarm::fuzz::deserialize<mw::GuardedPubSubType<PubSub>>(payload, sample);
}

template <class PubSub, class T>
void check(const std::vector<std::uint8_t>& payload) {
  T sample;
  if (!deserialize<PubSub>(payload, sample)) return;  // refused: fine

  // What was accepted is a value the generated code can write again, identically.
  const std::vector<std::uint8_t> once = swarm::fuzz::serialize<PubSub>(sample);
  T again;
  if (!swarm::fuzz::deserialize<PubSub>(once, again)) {
    std::fprintf(stderr, "fuzz_wire: a re-serialised sample does not deserialise\n");
    std::abort();
  }
  if (swarm::fuzz::serialize<PubSub>(again) != once) {
    std::fprintf(stderr, "fuzz_wire: serialise(deserialise(serialise(x))) != serialise(x)\n");
    std::abort();
  }
  PubSub type;
  eprosima::fastrtps::rtps::InstanceHandle_t handle;
  (void)type.getKey(&sample, &handle, false);
  validate(sample);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 2) return 0;
  const auto type = static_cast<WireType>(data[0] % swarm::fuzz::kNumWireTypes);
  const auto mode = static_cast<HeaderMode>(data[1] % swarm::fuzz::kNumHeaderModes);
  std::vector<std::uint8_t> payload;
  if (mode == HeaderMode::kLittleEndian) payload = {0x00, 0x01, 0x00, 0x00};
  if (mode == HeaderMode::kBigEndian) payload = {0x00, 0x00, 0x00, 0x00};
  payload.insert(payload.end(), data + 2, data + size);

  switch (type) {
    case WireType::kScenarioInfo: check<ScenarioInfoPubSubType, ScenarioInfo>(payload); break;
    case WireType::kRunStatus: check<RunStatusPubSubType, RunStatus>(payload); break;
    case WireType::kTickInfo: check<TickInfoPubSubType, TickInfo>(payload); break;
    case WireType::kUavState: check<UavStatePubSubType, UavState>(payload); break;
    case WireType::kTargetDistances:
      check<TargetDistancesPubSubType, TargetDistances>(payload);
      break;
    case WireType::kPose: check<PosePubSubType, Pose>(payload); break;
    case WireType::kControl: check<ControlPubSubType, Control>(payload); break;
    case WireType::kAgentStatus: check<AgentStatusPubSubType, AgentStatus>(payload); break;
  }
  return 0;
}
