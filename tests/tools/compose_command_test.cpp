// The `swarm compose` command as a user runs it (the binary, posix_spawn, no shell): it prints
// a file that parses; a bad scenario is a clear error with a non-zero exit and nothing on
// stdout; -o writes the file only on success; a hostile scenario name writes nothing without
// --out; the stack flags reach the file. The generator itself: compose_test.cpp.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <cerrno>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>
#include <vector>

#include "tests/support/test_dir.hpp"

namespace swarm::cli {
namespace {
namespace fs = std::filesystem;

struct Result {
  int rc = -1;
  std::string out, err;
};

/// Runs `swarm ARGS...` (posix_spawn from an argument vector, no shell) in `cwd`, with stdout
/// and stderr captured in files of `work`.
Result run_swarm(const std::vector<std::string>& args, const fs::path& work, const fs::path& cwd = {}) {
  const fs::path out = work / "stdout.txt", err = work / "stderr.txt";
  std::vector<std::string> argv_s = {SWARM_EXECUTABLE};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&fa, STDERR_FILENO, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (!cwd.empty()) posix_spawn_file_actions_addchdir_np(&fa, cwd.c_str());  // glibc >= 2.29
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  Result r;
  if (rc != 0) {
    r.err = "posix_spawn failed: " + std::to_string(rc);
    return r;
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  r.rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  auto slurp = [](const fs::path& p) {
    std::ifstream in(p);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

class ComposeCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::make_unique<swarm::testing::TestDir>();  // per tree and test, removed after
    work_ = dir_->path();
  }
  void TearDown() override { dir_.reset(); }
  std::unique_ptr<swarm::testing::TestDir> dir_;
  fs::path work_;
};

TEST_F(ComposeCommand, PrintsAFileThatParses) {
  const Result r = run_swarm({"compose", "paper_fig5", "--out", "/tmp/x", "--domain", "3"}, work_);
  ASSERT_EQ(r.rc, 0) << r.err;
  const YAML::Node doc = YAML::Load(r.out);
  EXPECT_EQ(doc["services"].size(), 4u);
  EXPECT_TRUE(doc["networks"]["swarm"]["internal"].as<bool>());
}

TEST_F(ComposeCommand, BadScenarioIsAClearErrorWithNothingOnStdout) {
  const fs::path bad = work_ / "bad.yaml";
  std::ofstream(bad) << "name: bad\nparams: {dt: 0.01, phi_deg: 95}\nuavs:\n  - {id: 1, x: 0, y: 0, z: 20}\n"
                        "targets:\n  - {id: 1, x: 10, y: 0}\n";
  Result r = run_swarm({"compose", bad.string()}, work_);
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("bad.yaml:2: params.phi_deg"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;

  r = run_swarm({"compose", "no_such_scenario"}, work_);
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("no_such_scenario"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty());

  r = run_swarm({"compose", "paper_fig5", "--set", "nonsense=1"}, work_);
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("nonsense"), std::string::npos) << r.err;

  r = run_swarm({"compose", "paper_fig5", "--subnet", "10.0.0.0/29x"}, work_);
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("--subnet"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty());

  r = run_swarm({"compose", "paper_fig5", "--domain", "300"}, work_);
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("--domain"), std::string::npos) << r.err;
}

TEST_F(ComposeCommand, OutputFileIsWrittenOnlyOnSuccess) {
  const fs::path file = work_ / "compose.yaml";
  Result r = run_swarm({"compose", "paper_fig5", "--subnet", "10.9.9.9/24", "-o", file.string()}, work_);
  EXPECT_EQ(r.rc, 2);
  EXPECT_FALSE(fs::exists(file));
  r = run_swarm({"compose", "paper_fig5", "-o", file.string()}, work_);
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_TRUE(r.out.empty());
  EXPECT_EQ(YAML::LoadFile(file.string())["services"].size(), 4u);
  EXPECT_FALSE(fs::exists(file.string() + ".tmp"));
}

TEST_F(ComposeCommand, AHostileScenarioNameWritesNothingWithoutOut) {
  const fs::path file = work_ / "hostile.yaml";
  std::ofstream(file) << "name: \"../../x'$(touch PWNED)'y\"\nparams: {dt: 0.01, t_end: 1}\n"
                         "uavs:\n  - {id: 1, x: 0, y: 0, z: 20}\ntargets:\n  - {id: 1, x: 10, y: 0}\n";
  const fs::path yaml = work_ / "compose.yaml";
  Result r = run_swarm({"compose", file.string(), "-o", yaml.string()}, work_, work_);
  EXPECT_EQ(r.rc, 2) << r.err;
  EXPECT_NE(r.err.find("hostile.yaml:0: name:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--out"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty());
  EXPECT_FALSE(fs::exists(yaml));
  EXPECT_FALSE(fs::exists(work_ / "PWNED"));
  EXPECT_FALSE(fs::exists(work_ / "out"));
  // With --out it is an ordinary scenario.
  r = run_swarm({"compose", file.string(), "--out", (work_ / "o").string(), "-o", yaml.string()}, work_, work_);
  ASSERT_EQ(r.rc, 0) << r.err;
  const YAML::Node doc = YAML::LoadFile(yaml.string());
  EXPECT_EQ(doc["services"]["sim"]["volumes"][0]["source"].as<std::string>(), (work_ / "o").string());
  EXPECT_FALSE(fs::exists(work_ / "PWNED"));
}

TEST_F(ComposeCommand, StackFlagsOnTheCommandLine) {
  Result r = run_swarm({"compose", "paper_fig5", "--stack", "--no-encrypt", "--placement",
                        "uav-2=node.hostname==b", "--out", (work_ / "o").string()},
                       work_);
  ASSERT_EQ(r.rc, 0) << r.err;
  const YAML::Node doc = YAML::Load(r.out);
  EXPECT_EQ(doc["services"]["uav-2"]["deploy"]["placement"]["constraints"][0].as<std::string>(),
            "node.hostname == b");
  EXPECT_FALSE(doc["networks"]["swarm"]["driver_opts"]);
  for (const std::vector<std::string>& bad :
       {std::vector<std::string>{"compose", "paper_fig5", "--no-encrypt"},
        std::vector<std::string>{"compose", "paper_fig5", "--placement", "sim=node.role==manager"},
        std::vector<std::string>{"compose", "paper_fig5", "--stack", "--placement", "uav-7=a==b"}}) {
    r = run_swarm(bad, work_);
    EXPECT_EQ(r.rc, 2) << bad.back() << ": " << r.err;
    EXPECT_TRUE(r.out.empty()) << bad.back();
  }
}

}  // namespace
}  // namespace swarm::cli
