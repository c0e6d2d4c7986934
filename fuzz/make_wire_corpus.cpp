// Writes the seed corpus of fuzz_wire: a few samples of every wire type as the generated
// code serialises them, each behind the two fuzz_wire selector bytes (fuzz/wire_types.hpp).
//   make_wire_corpus DIR     (cmake --build build-fuzz --target fuzz_wire_corpus)
// Files: DIR/<Type>-<variant>.cdr; variants "raw" carry the CDR encapsulation (header mode
// kRaw), "le" have it stripped and let fuzz_wire put a little-endian one in front.

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "common/scenario.hpp"
#include "common/scenario_yaml.hpp"
#include "fuzz/wire_types.hpp"

namespace {

using namespace swarm::msgs;
using swarm::fuzz::HeaderMode;
using swarm::fuzz::WireType;

std::filesystem::path g_dir;
int g_files = 0;

void write(WireType type, const std::string& variant, HeaderMode mode,
           const std::vector<std::uint8_t>& serialized) {
  std::vector<std::uint8_t> bytes{static_cast<std::uint8_t>(type), static_cast<std::uint8_t>(mode)};
  const std::size_t skip = mode == HeaderMode::kRaw ? 0 : 4;  // the encapsulation
  bytes.insert(bytes.end(), serialized.begin() + static_cast<std::ptrdiff_t>(skip), serialized.end());
  const auto path = g_dir / (std::string(swarm::fuzz::name(type)) + "-" + variant + ".cdr");
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  if (!out) {
    std::fprintf(stderr, "make_wire_corpus: cannot write %s\n", path.c_str());
    std::exit(1);
  }
  ++g_files;
}

/// Both header variants of one sample.
template <class PubSub, class T>
void emit(WireType type, const std::string& variant, T sample) {
  const auto bytes = swarm::fuzz::serialize<PubSub>(sample);
  write(type, variant + "-raw", HeaderMode::kRaw, bytes);
  write(type, variant + "-le", HeaderMode::kLittleEndian, bytes);
}

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

void scenario_infos() {
  for (const char* name : {"paper_fig2", "moving_targets"}) {
    ScenarioInfo s;
    s.run_id(0x1234'5678'9abc'def0ULL);
    s.name(name);
    const std::string text = swarm::scenario_to_yaml(swarm::load_scenario(name));
    s.scenario_yaml(std::vector<std::uint8_t>(text.begin(), text.end()));
    s.mode("lockstep");
    s.num_uavs(4);
    s.liveliness_lease_s(2.0);
    emit<ScenarioInfoPubSubType>(WireType::kScenarioInfo, name, s);
  }
  ScenarioInfo bad;
  bad.run_id(1);
  bad.name("x");
  const std::string unclosed = "name: [unclosed";
  bad.scenario_yaml(std::vector<std::uint8_t>(unclosed.begin(), unclosed.end()));
  bad.mode("realtime");
  bad.num_uavs(-1);
  bad.liveliness_lease_s(kNaN);
  emit<ScenarioInfoPubSubType>(WireType::kScenarioInfo, "bad", bad);
}

void run_statuses() {
  RunStatus s;
  s.run_id(7);
  s.phase(RUN_RUNNING);
  s.tick(120);
  std::vector<LiveUav> live;
  for (int id : {1, 2, 3, 4}) {
    LiveUav l;
    l.uav_id(id);
    l.participant()[0] = static_cast<std::uint8_t>(id);
    live.push_back(l);
  }
  s.live_uavs(live);
  emit<RunStatusPubSubType>(WireType::kRunStatus, "running", s);
  s.phase(RUN_GATHERING);
  s.tick(-1);
  s.live_uavs({});
  emit<RunStatusPubSubType>(WireType::kRunStatus, "gathering", s);
}

void tick_infos() {
  TickInfo t;
  t.run_id(7);
  t.tick(120);
  t.t(1.2);
  t.round(0);
  t.roster({1, 2, 3, 4});
  t.finished(false);
  emit<TickInfoPubSubType>(WireType::kTickInfo, "tick", t);
  t.round(1);
  t.roster({4, 2});
  t.finished(true);
  t.t(kNaN);
  emit<TickInfoPubSubType>(WireType::kTickInfo, "finished", t);
}

void uav_states() {
  UavState s;
  s.uav_id(3);
  s.run_id(7);
  s.tick(120);
  s.t(1.2);
  s.rx(10.0); s.ry(-5.0); s.theta(0.3); s.v(10.0); s.omega(0.01); s.rz(20.0); s.vz(0.0);
  s.status(ACTIVE);
  emit<UavStatePubSubType>(WireType::kUavState, "active", s);
  s.status(FAULT_DIVERGED);
  s.rx(kInf);
  s.tick(-3);
  emit<UavStatePubSubType>(WireType::kUavState, "diverged", s);
}

void target_distances() {
  TargetDistances d;
  d.uav_id(2);
  d.run_id(7);
  d.tick(120);
  d.inside_area(true);
  d.gamma_x(1.0); d.gamma_y(2.0); d.gamma_z(20.0);
  d.distances({12.5, 30.0, 4.25, 80.0});
  emit<TargetDistancesPubSubType>(WireType::kTargetDistances, "row", d);
  d.distances({-1.0, kNaN});
  d.inside_area(false);
  emit<TargetDistancesPubSubType>(WireType::kTargetDistances, "bad", d);
}

void poses() {
  Pose p;
  p.uav_id(1);
  p.run_id(7);
  p.tick(120);
  p.rx(3.0); p.ry(4.0); p.rz(20.0); p.theta(1.0); p.v(9.0); p.vz(0.1);
  p.gamma_x(3.5); p.gamma_y(5.0); p.gamma_z(20.0);
  emit<PosePubSubType>(WireType::kPose, "pose", p);
  p.uav_id(99);
  p.gamma_x(kNaN);
  emit<PosePubSubType>(WireType::kPose, "bad", p);
}

void controls() {
  Control c;
  c.uav_id(4);
  c.run_id(7);
  c.tick(120);
  c.round(0);
  c.u1(0.5); c.u2(-0.1); c.u3(0.0);
  c.assigned_target(2);
  c.assignment_digest(0xcbf2'9ce4'8422'2325ULL);
  emit<ControlPubSubType>(WireType::kControl, "control", c);
  TableAssignment a;  // under emulated links: the table's assignment
  a.uav_id(3);
  a.target_index(0);
  TableAssignment own;
  own.uav_id(4);
  own.target_index(2);
  c.table_rows(1);
  c.table_age_sum(2);
  c.table_age_max(2);
  c.table_assignment({a, own});
  emit<ControlPubSubType>(WireType::kControl, "linked", c);
  c.assigned_target(-1);
  c.u2(kInf);
  c.round(-5);
  emit<ControlPubSubType>(WireType::kControl, "bad", c);
}

void agent_statuses() {
  AgentStatus a;
  a.uav_id(4);
  a.run_id(7);
  a.state(AGENT_READY);
  a.pid(4242);
  a.rejected_samples(0);
  emit<AgentStatusPubSubType>(WireType::kAgentStatus, "ready", a);
  a.state(AGENT_LEAVING);
  a.rejected_samples(17);
  emit<AgentStatusPubSubType>(WireType::kAgentStatus, "leaving", a);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_wire_corpus DIR\n");
    return 2;
  }
  g_dir = argv[1];
  std::filesystem::create_directories(g_dir);
  scenario_infos();
  run_statuses();
  tick_infos();
  uav_states();
  target_distances();
  poses();
  controls();
  agent_statuses();
  std::printf("make_wire_corpus: %d files in %s\n", g_files, g_dir.c_str());
  return 0;
}
