#include "bench/pose_schedule.hpp"

#include <algorithm>
#include <charconv>
#include <istream>
#include <ostream>
#include <sstream>
#include <stdexcept>

#include "agent/agent_core.hpp"
#include "agent/pose_addressing.hpp"
#include "sim/plant.hpp"
#include "sim/swarm_guidance.hpp"

namespace swarm::bench {

namespace {

constexpr const char* kMagic = "dds-swarm pose schedule 1";

std::string ids_text(const std::vector<int>& ids) {
  if (ids.empty()) return "-";
  std::string s;
  for (int id : ids) {
    if (!s.empty()) s += ',';
    s += std::to_string(id);
  }
  return s;
}

}  // namespace

std::uint64_t PoseSchedule::pose_deliveries() const {
  std::uint64_t total = 0;
  for (int i = 0; i < num_uavs; ++i) {
    std::vector<int> current = initial[static_cast<std::size_t>(i)];
    for (const PoseStep& step : steps[static_cast<std::size_t>(i)]) {
      if (step.readdress) current = *step.readdress;
      if (!step.peers.empty()) total += current.size();
    }
  }
  return total;
}

double PoseSchedule::mean_pose_peers() const {
  std::uint64_t peers = 0, samples = 0;
  for (const auto& agent : steps) {
    for (const PoseStep& step : agent) {
      peers += step.peers.size();
      ++samples;
    }
  }
  return samples == 0 ? 0.0 : static_cast<double>(peers) / static_cast<double>(samples);
}

int PoseSchedule::initial_writers_to(int id) const {
  int writers = 0;
  for (int j = 1; j <= num_uavs; ++j) {
    if (j == id) continue;
    const auto& r = initial[static_cast<std::size_t>(j - 1)];
    for (int x : r) writers += x == id ? 1 : 0;
  }
  return writers;
}

PoseSchedule pose_schedule_of(const Scenario& scenario) {
  const int n = static_cast<int>(scenario.uavs.size());
  for (int i = 0; i < n; ++i) {
    if (scenario.uavs[static_cast<std::size_t>(i)].id != i + 1) {
      throw std::invalid_argument("pose schedule: scenario " + scenario.name +
                                  " must have UAV ids 1.." + std::to_string(n) +
                                  " in order (the bare pattern's ids)");
    }
  }
  PoseSchedule schedule;
  schedule.num_uavs = n;
  schedule.num_ticks = scenario.params.num_steps() + 1;
  schedule.num_targets = static_cast<int>(scenario.targets.size());
  std::vector<AgentCore> cores;
  cores.reserve(static_cast<std::size_t>(n));
  for (const UavSpec& u : scenario.uavs) cores.emplace_back(scenario, u.id);
  std::vector<middleware::PoseAddressing> addressing;
  addressing.reserve(static_cast<std::size_t>(n));
  for (const AgentCore& core : cores) {
    addressing.emplace_back(core);
    schedule.initial.push_back(addressing.back().initial_recipients());
  }
  schedule.steps.resize(static_cast<std::size_t>(n));

  Plant plant(scenario);
  SwarmGuidance guidance(scenario);
  TickRecord record;
  std::vector<InputVector> controls;
  std::vector<DistanceRow> table;
  for (std::int64_t k = 0; k < schedule.num_ticks; ++k) {
    guidance.decide(plant, record, controls);
    table.clear();
    for (const UavTickRecord& u : record.uavs) {
      if (u.status != VehicleStatus::kActive) continue;
      table.push_back(cores[static_cast<std::size_t>(u.id - 1)].own_row(record.t, u.x));
    }
    for (int i = 0; i < n; ++i) {
      PoseStep step;
      const auto own = std::find_if(table.begin(), table.end(),
                                    [i](const DistanceRow& r) { return r.uav_id == i + 1; });
      if (own != table.end()) {  // an inactive UAV's agent has left the tick protocol
        step.peers = cores[static_cast<std::size_t>(i)].pose_peers(table, own->gamma);
        step.readdress = addressing[static_cast<std::size_t>(i)].update(k, table, own->gamma);
      }
      schedule.steps[static_cast<std::size_t>(i)].push_back(std::move(step));
    }
    if (k + 1 < schedule.num_ticks) plant.step(controls);
  }
  return schedule;
}

void write_pose_schedule(const PoseSchedule& s, std::ostream& out) {
  out << kMagic << '\n'
      << "uavs " << s.num_uavs << " ticks " << s.num_ticks << " targets " << s.num_targets << '\n';
  for (int i = 0; i < s.num_uavs; ++i) {
    out << "-1 " << i + 1 << " - " << ids_text(s.initial[static_cast<std::size_t>(i)]) << '\n';
  }
  for (std::int64_t k = 0; k < s.num_ticks; ++k) {
    for (int i = 0; i < s.num_uavs; ++i) {
      const PoseStep& step = s.steps[static_cast<std::size_t>(i)][static_cast<std::size_t>(k)];
      out << k << ' ' << i + 1 << ' ' << ids_text(step.peers) << ' '
          << (step.readdress ? ids_text(*step.readdress) : std::string("=")) << '\n';
    }
  }
}

PoseSchedule read_pose_schedule(std::istream& in, const std::string& where) {
  int line_no = 0;
  std::string line;
  auto fail = [&](const std::string& what) -> std::runtime_error {
    return std::runtime_error(where + ":" + std::to_string(line_no) + ": " + what);
  };
  auto next_line = [&]() {
    if (!std::getline(in, line)) {
      ++line_no;
      throw fail("unexpected end of the pose schedule");
    }
    ++line_no;
  };
  next_line();
  if (line != kMagic) throw fail(std::string("not a pose schedule (expected '") + kMagic + "')");
  PoseSchedule s;
  next_line();
  {
    std::istringstream head(line);
    std::string w1, w2, w3, rest;
    if (!(head >> w1 >> s.num_uavs >> w2 >> s.num_ticks >> w3 >> s.num_targets) || w1 != "uavs" ||
        w2 != "ticks" || w3 != "targets" || (head >> rest)) {
      throw fail("expected 'uavs N ticks T targets M'");
    }
    if (s.num_uavs < 1 || s.num_uavs > 100000 || s.num_ticks < 1 || s.num_ticks > 100000000 ||
        s.num_targets < 0 || s.num_targets > 100000) {
      throw fail("N, T or M out of range");
    }
  }
  const int n = s.num_uavs;
  auto parse_ids = [&](const std::string& text) {
    std::vector<int> ids;
    if (text == "-") return ids;
    const char* p = text.data();
    const char* end = p + text.size();
    while (true) {
      int id = 0;
      const auto [q, ec] = std::from_chars(p, end, id);
      if (ec != std::errc() || id < 1 || id > n || (!ids.empty() && id <= ids.back())) {
        throw fail("bad id list '" + text + "' (ascending ids in 1.." + std::to_string(n) + ")");
      }
      ids.push_back(id);
      if (q == end) break;
      if (*q != ',') throw fail("bad id list '" + text + "'");
      p = q + 1;
    }
    return ids;
  };
  s.initial.resize(static_cast<std::size_t>(n));
  s.steps.resize(static_cast<std::size_t>(n));
  for (auto& agent : s.steps) agent.reserve(static_cast<std::size_t>(s.num_ticks));
  for (std::int64_t k = -1; k < s.num_ticks; ++k) {
    for (int id = 1; id <= n; ++id) {
      next_line();
      std::istringstream fields(line);
      std::int64_t lk = 0;
      int lid = 0;
      std::string peers, recipients, rest;
      if (!(fields >> lk >> lid >> peers >> recipients) || (fields >> rest)) {
        throw fail("expected '<tick> <id> <peers> <recipients>'");
      }
      if (lk != k || lid != id) {
        throw fail("expected tick " + std::to_string(k) + " id " + std::to_string(id));
      }
      if (k < 0) {
        if (peers != "-") throw fail("the address before the run has no peers ('-')");
        s.initial[static_cast<std::size_t>(id - 1)] = parse_ids(recipients);
        continue;
      }
      PoseStep step;
      step.peers = parse_ids(peers);
      if (recipients != "=") step.readdress = parse_ids(recipients);
      s.steps[static_cast<std::size_t>(id - 1)].push_back(std::move(step));
    }
  }
  return s;
}

}  // namespace swarm::bench
