// The replay page's data writer (viewer/replay.hpp): the decimation rule, the data read
// back against trajectory.csv, bad / missing / truncated run folders, the page text and the
// atomic write.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <string>

#include "sim/in_process_run.hpp"
#include "tests/support/csv.hpp"
#include "tests/support/test_dir.hpp"
#include "viewer/replay.hpp"

namespace swarm::viewer {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// 3 UAVs, 2 targets (one moving), dt 0.1, 21 ticks.
const char* kScenario = R"(name: replay_unit
description: "a test </script><b>"
params: {dt: 0.1, t_end: 2, D: {l: 80, w: 80}}
uavs:
  - {id: 7, x: -30, y: 0, z: 20, theta_deg: 0, v: 10}
  - {id: 3, x: 30, y: 5, z: 20, theta_deg: 180, v: 10}
  - {id: 5, x: 0, y: 30, z: 20, theta_deg: -90, v: 10}
targets:
  - {id: 1, x: 10, y: 0}
  - {id: 2, x: -10, y: 0, motion: {type: constant_velocity, vx: 1, vy: 0}}
)";

Scenario scenario() { return parse_scenario(kScenario, "replay_unit.yaml"); }

void run_into(const fs::path& dir, const Scenario& s, std::int64_t every = 1) {
  RunRecorder recorder(s, dir, every);
  run_in_process(s, recorder);
  recorder.finish({{"mode", "in-process"}});
}

std::vector<std::int32_t> decode_int32(const std::string& b64) {
  auto value = [](char c) -> int {
    if (c >= 'A' && c <= 'Z') return c - 'A';
    if (c >= 'a' && c <= 'z') return c - 'a' + 26;
    if (c >= '0' && c <= '9') return c - '0' + 52;
    return c == '+' ? 62 : 63;
  };
  std::vector<unsigned char> bytes;
  for (std::size_t i = 0; i + 3 < b64.size(); i += 4) {
    const unsigned v = (value(b64[i]) << 18) | (value(b64[i + 1]) << 12) |
                       (b64[i + 2] == '=' ? 0 : value(b64[i + 2]) << 6) | (b64[i + 3] == '=' ? 0 : value(b64[i + 3]));
    bytes.push_back(static_cast<unsigned char>(v >> 16));
    if (b64[i + 2] != '=') bytes.push_back(static_cast<unsigned char>(v >> 8));
    if (b64[i + 3] != '=') bytes.push_back(static_cast<unsigned char>(v));
  }
  std::vector<std::int32_t> out(bytes.size() / 4);
  for (std::size_t i = 0; i < out.size(); ++i) {
    std::uint32_t u = 0;
    for (int b = 0; b < 4; ++b) u |= static_cast<std::uint32_t>(bytes[i * 4 + b]) << (8 * b);
    out[i] = static_cast<std::int32_t>(u);
  }
  return out;
}

std::string error_of(const fs::path& dir, const Scenario& s) {
  try {
    build_replay_data(dir, s);
  } catch (const ReplayError& e) {
    return e.what();
  }
  return "(no error)";
}

void write_text(const fs::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out << text;
}

TEST(ReplayPlan, FramesAndWindows) {
  const ReplayOptions d;
  // paper_fig5: 8001 ticks, 3 UAVs -> 2000 frames of 5 ticks.
  EXPECT_EQ(plan_frames(8000, 3, d).frames, 2000);
  EXPECT_EQ(plan_frames(8000, 3, d).window, 5);
  // 10,000 UAVs x 8,000 ticks: 1.5e6 cells -> 150 frames of ceil(8000 / 150) = 54 ticks.
  EXPECT_EQ(plan_frames(7999, 10000, d).frames, 150);
  EXPECT_EQ(plan_frames(7999, 10000, d).window, 54);
  // Short runs keep every tick.
  EXPECT_EQ(plan_frames(20, 3, d).window, 1);
  // Never fewer than 2 frames.
  EXPECT_EQ(plan_frames(100, 100'000'000, d).frames, 2);
}

TEST(ReplayData, FramesMatchTrajectoryAndRule) {
  swarm::testing::TestDir dir;
  const Scenario s = scenario();
  run_into(dir.path(), s);
  ReplayOptions options;
  options.max_frames = 4;  // 21 ticks -> windows of 6: frames at 0, 6, 12, 18 and the last, 20
  const json data = build_replay_data(dir.path(), s, options);
  EXPECT_EQ(data.at("frame_ticks"), json({0, 6, 12, 18, 20}));
  EXPECT_EQ(data.at("uavs"), json({3, 5, 7}));
  EXPECT_EQ(data.at("decimation").at("window_ticks"), 6);
  EXPECT_EQ(data.at("decimation").at("recorded_ticks"), 21);

  const swarm::testing::CsvTable csv = swarm::testing::read_csv(dir / "trajectory.csv");
  const std::vector<std::int32_t> pos = decode_int32(data.at("positions").get<std::string>());
  ASSERT_EQ(pos.size(), 5u * 3u * 5u);
  // Rows: 3 per tick in id order; frame f = tick k.
  const auto ticks = data.at("frame_ticks").get<std::vector<int>>();
  const std::size_t cols[] = {csv.column("rx"), csv.column("ry"), csv.column("rz"), csv.column("gamma_x"),
                              csv.column("gamma_y")};
  for (std::size_t f = 0; f < ticks.size(); ++f) {
    for (std::size_t i = 0; i < 3; ++i) {
      const std::size_t row = static_cast<std::size_t>(ticks[f]) * 3 + i;
      for (int c = 0; c < 5; ++c) {
        EXPECT_EQ(pos[(f * 3 + i) * 5 + c], std::lround(csv.number(row, cols[c]) * 100.0))
            << "frame " << f << " uav " << i << " col " << c;
      }
    }
  }
  // Minimum separation: the minimum over every tick of the frame's window.
  std::vector<double> per_tick(21, std::numeric_limits<double>::infinity());
  for (int k = 0; k < 21; ++k) {
    for (int a = 0; a < 3; ++a) {
      for (int b = a + 1; b < 3; ++b) {
        double d2 = 0;
        for (std::size_t c : {csv.column("rx"), csv.column("ry"), csv.column("rz")}) {
          const double d = csv.number(k * 3 + a, c) - csv.number(k * 3 + b, c);
          d2 += d * d;
        }
        per_tick[k] = std::min(per_tick[k], std::sqrt(d2));
      }
    }
  }
  const int windows[][2] = {{0, 6}, {6, 12}, {12, 18}, {18, 21}, {20, 21}};
  for (std::size_t f = 0; f < 5; ++f) {
    double m = std::numeric_limits<double>::infinity();
    for (int k = windows[f][0]; k < windows[f][1]; ++k) m = std::min(m, per_tick[k]);
    EXPECT_NEAR(data.at("min_sep").at(f).get<double>(), m, 0.005) << "frame " << f;
  }
  // The moving target 2 at frame 4 (t = 2 s): x = -10 + 2 = -8 m; the centroid (1, 0).
  const std::vector<std::int32_t> tp = decode_int32(data.at("target_positions").get<std::string>());
  ASSERT_EQ(tp.size(), 5u * 3u * 2u);
  EXPECT_EQ(tp[(4 * 3 + 1) * 2], -800);
  EXPECT_EQ(tp[(4 * 3 + 2) * 2], 100);
  // Every UAV's assignment at frame 0 is in the change list.
  const json& assign = data.at("assign");
  ASSERT_GE(assign.size(), 9u);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_EQ(assign.at(3 * i + 1), 0);
}

TEST(ReplayData, RecordedEveryKthTick) {
  swarm::testing::TestDir dir;
  const Scenario s = scenario();
  run_into(dir.path(), s, 3);  // ticks 0, 3, ..., 18 and 20
  ReplayOptions options;
  options.max_frames = 4;
  const json data = build_replay_data(dir.path(), s, options);
  // Windows of 6 ticks: first recorded 0, 6, 12, 18; then the last tick 20.
  EXPECT_EQ(data.at("frame_ticks"), json({0, 6, 12, 18, 20}));
  EXPECT_EQ(data.at("decimation").at("recorded_ticks"), 8);
}

TEST(ReplayData, BadInputNamesFileAndLine) {
  swarm::testing::TestDir dir;
  const Scenario s = scenario();
  run_into(dir.path(), s);
  const std::string csv = swarm::testing::read_text(dir / "trajectory.csv");
  const std::string summary = swarm::testing::read_text(dir / "summary.json");
  const fs::path traj = dir / "trajectory.csv";
  const std::string t = traj.string();

  EXPECT_EQ(error_of(dir / "nope", s), (dir / "nope").string() + ":0: no such run folder");

  write_text(traj, csv.substr(0, csv.size() - 7));  // cut inside the last row
  EXPECT_EQ(error_of(dir.path(), s), t + ":64: last line has no newline: the file is truncated");

  std::size_t cut = 0;
  for (int n = 0; n < 31; ++n) cut = csv.find('\n', cut) + 1;  // header + 30 rows = ticks 0..9
  write_text(traj, csv.substr(0, cut));
  EXPECT_EQ(error_of(dir.path(), s),
            t + ":31: the last row is at tick 9 but the run has 20 ticks: the file is truncated");

  write_text(traj, csv.substr(0, cut) + "0.9,3,1,2\n");
  EXPECT_EQ(error_of(dir.path(), s), t + ":32: malformed row (column 4 of 15; truncated?)");

  write_text(traj, csv.substr(0, cut) + "1,42,1,2,3,4,5,6,7,8,9,10,11,12,-1\n");
  EXPECT_EQ(error_of(dir.path(), s), t + ":32: uav id 42 is not a UAV of scenario replay_unit");

  write_text(traj, csv.substr(0, cut) + "0.1,3,1,2,3,4,5,6,7,8,9,10,11,12,-1\n");
  EXPECT_EQ(error_of(dir.path(), s), t + ":32: t goes backwards");

  write_text(traj, "t,id,rx\n");
  EXPECT_NE(error_of(dir.path(), s).find(t + ":1: header is not"), std::string::npos);

  write_text(traj, "");
  EXPECT_EQ(error_of(dir.path(), s), t + ":0: empty file (truncated?)");

  // UAV 5 has no row at the first tick.
  write_text(traj, csv.substr(0, csv.find('\n') + 1) + "0,3,1,2,3,4,5,6,7,8,9,10,11,12,-1\n"
                                                     "0,7,1,2,3,4,5,6,7,8,9,10,11,12,-1\n");
  EXPECT_EQ(error_of(dir.path(), s), t + ":3: uav 5 has no row at t = 0");

  write_text(traj, csv);
  const fs::path sum = dir / "summary.json";
  write_text(sum, summary.substr(0, summary.size() / 2));
  EXPECT_NE(error_of(dir.path(), s).find(sum.string() + ":0: not valid JSON"), std::string::npos);
  fs::remove(sum);
  EXPECT_NE(error_of(dir.path(), s).find(sum.string() + ":0: cannot open"), std::string::npos);
  write_text(sum, summary);

  // The scenario must be the run's (here: another t_end).
  const Scenario other = parse_scenario(kScenario, "replay_unit.yaml", {{"t_end", "3"}});
  EXPECT_NE(error_of(dir.path(), other).find(sum.string() + ":0: the run (scenario \"replay_unit\""),
            std::string::npos);
  EXPECT_EQ(error_of(dir.path(), s), "(no error)");
}

TEST(ReplayPage, DataCannotCloseTheScript) {
  swarm::testing::TestDir dir;
  const Scenario s = scenario();
  run_into(dir.path(), s);
  const std::string page = render_replay_html(build_replay_data(dir.path(), s));
  EXPECT_EQ(page.find("@SWARM_REPLAY_DATA@"), std::string::npos);
  EXPECT_EQ(page.find("</script><b>"), std::string::npos);
  EXPECT_NE(page.find("a test \\u003c/script>\\u003cb>"), std::string::npos);
  // Self-contained: no external reference.
  for (const char* ref : {"src=\"http", "href=\"http", "<link", "import("}) {
    EXPECT_EQ(page.find(ref), std::string::npos) << ref;
  }
}

TEST(ReplayWrite, AtomicAndKeepsPageOnFailure) {
  swarm::testing::TestDir dir;
  const Scenario s = scenario();
  run_into(dir.path(), s);
  const fs::path page = write_replay(dir.path(), s);
  EXPECT_EQ(page, dir / "replay.html");
  EXPECT_GT(fs::file_size(page), 1000u);
  EXPECT_FALSE(fs::exists(dir / "replay.html.partial"));
  const std::string before = swarm::testing::read_text(page);
  fs::remove(dir / "trajectory.csv");
  EXPECT_THROW(write_replay(dir.path(), s), ReplayError);
  EXPECT_EQ(swarm::testing::read_text(page), before);
  EXPECT_FALSE(fs::exists(dir / "replay.html.partial"));
}

TEST(ReplayScenario, FromSummaryOrArgument) {
  swarm::testing::TestDir dir;
  Scenario s = load_scenario("paper_fig5", {{"t_end", "0.05"}});
  run_into(dir.path(), s);
  EXPECT_EQ(scenario_of_run(dir.path(), "", {{"t_end", "0.05"}}).name, "paper_fig5");
  EXPECT_NO_THROW(write_replay(dir.path(), scenario_of_run(dir.path(), "", {{"t_end", "0.05"}})));
  // Without the override: the builtin is not the run.
  EXPECT_THROW(write_replay(dir.path(), scenario_of_run(dir.path(), "", {})), ReplayError);
  EXPECT_THROW(scenario_of_run(dir / "missing", "", {}), ReplayError);
}

}  // namespace
}  // namespace swarm::viewer
