// swarm::process: exit statuses and signals, log capture, the passed descriptor, terminate
// then kill, spawn failures. Children are /bin/sh one-liners given as an argument vector (the
// library itself never uses a shell) and /bin/true, /bin/false, /bin/sleep.
#include "tools/process/process.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using swarm::process::Child;
using swarm::process::ExitStatus;
using swarm::process::SpawnError;
using swarm::process::SpawnOptions;

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

class ProcessTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("swarm_process_test_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  SpawnOptions sh(const std::string& script) {
    SpawnOptions o;
    o.argv = {"/bin/sh", "-c", script};
    o.log = dir_ / "log.txt";
    return o;
  }
  fs::path dir_;
  swarm::process::DefaultSigchld sigchld_;
};

TEST_F(ProcessTest, TrueAndFalse) {
  Child t = Child::spawn({.argv = {"/bin/true"}});
  const ExitStatus st = t.wait();
  EXPECT_TRUE(st.exited());
  EXPECT_TRUE(st.ok());
  EXPECT_EQ(st.code(), 0);
  EXPECT_FALSE(t.running());
  EXPECT_EQ(st.describe(), "exited with status 0");

  Child f = Child::spawn({.argv = {"/bin/false"}});
  const auto fs = f.wait_for(5s);
  ASSERT_TRUE(fs);
  EXPECT_FALSE(fs->ok());
  EXPECT_EQ(fs->code(), 1);
  EXPECT_EQ(fs->shell_code(), 1);
  EXPECT_FALSE(fs->signaled());
}

TEST_F(ProcessTest, ExitCodeAndArgumentsVerbatim) {
  // Arguments reach the child as they are: no shell splitting or expansion of $ and spaces.
  Child c = Child::spawn(sh("[ \"$0\" = 'a b $HOME' ] && exit 42; exit 1"));  // $0 = /bin/sh
  SpawnOptions o = sh("[ \"$0\" = 'a b $HOME' ] && exit 42; exit 1");
  o.argv.push_back("a b $HOME");
  Child d = Child::spawn(o);
  EXPECT_EQ(d.wait().code(), 42);
  EXPECT_EQ(c.wait().code(), 1);
}

TEST_F(ProcessTest, SignalIsReported) {
  Child c = Child::spawn(sh("kill -KILL $$"));
  const ExitStatus st = c.wait();
  EXPECT_TRUE(st.signaled());
  EXPECT_EQ(st.signal(), SIGKILL);
  EXPECT_EQ(st.code(), -1);
  EXPECT_EQ(st.shell_code(), 128 + SIGKILL);
  EXPECT_EQ(st.describe(), "killed by signal 9 (SIGKILL)");
}

TEST_F(ProcessTest, LogCapturesStdoutAndStderr) {
  SpawnOptions o = sh("echo out; echo err >&2; read x; echo \"stdin: [$x]\"");
  Child c = Child::spawn(o);
  ASSERT_TRUE(c.wait().ok());
  EXPECT_EQ(slurp(o.log), "out\nerr\nstdin: []\n");  // stdin is /dev/null
  // Truncated by default, appended on request.
  Child again = Child::spawn(sh("echo second"));
  again.wait();
  EXPECT_EQ(slurp(o.log), "second\n");
  SpawnOptions a = sh("echo third");
  a.append_log = true;
  Child appended = Child::spawn(a);
  appended.wait();
  EXPECT_EQ(slurp(o.log), "second\nthird\n");
}

TEST_F(ProcessTest, LogFolderIsCreated) {
  SpawnOptions o = sh("echo deep");
  o.log = dir_ / "a" / "b" / "log.txt";
  Child::spawn(o).wait();
  EXPECT_EQ(slurp(o.log), "deep\n");
}

TEST_F(ProcessTest, PassedDescriptorReachesTheChild) {
  int p[2];
  ASSERT_EQ(::pipe2(p, O_CLOEXEC), 0);
  SpawnOptions o = sh("echo \"hello on $0\" >&" + std::to_string(p[1]));
  o.argv.push_back(std::to_string(p[1]));
  o.pass_fd = p[1];
  Child c = Child::spawn(o);
  ::close(p[1]);
  std::string got;
  char buf[256];
  ssize_t n;
  while ((n = ::read(p[0], buf, sizeof buf)) > 0) got.append(buf, static_cast<std::size_t>(n));
  ::close(p[0]);
  EXPECT_TRUE(c.wait().ok());
  EXPECT_EQ(got, "hello on " + std::to_string(p[1]) + "\n");
}

TEST_F(ProcessTest, OtherDescriptorsAreNotInherited) {
  int p[2];
  ASSERT_EQ(::pipe(p), 0);  // not even without O_CLOEXEC
  SpawnOptions o = sh("echo x >&" + std::to_string(p[1]) + " 2>/dev/null && exit 0; exit 9");
  Child c = Child::spawn(o);
  EXPECT_EQ(c.wait().code(), 9);
  ::close(p[0]);
  ::close(p[1]);
}

TEST_F(ProcessTest, PollDoesNotBlock) {
  Child c = Child::spawn({.argv = {"/bin/sleep", "30"}});
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_FALSE(c.poll());
  EXPECT_FALSE(c.wait_for(0.05s));
  EXPECT_TRUE(c.running());
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 2s);
  EXPECT_TRUE(c.signal(SIGTERM));
  const ExitStatus st = c.wait();
  EXPECT_EQ(st.signal(), SIGTERM);
  EXPECT_FALSE(c.signal(SIGTERM));  // reaped: never signalled again
}

TEST_F(ProcessTest, TerminateEndsASleeperBySigterm) {
  Child c = Child::spawn({.argv = {"/bin/sleep", "30"}});
  const auto t0 = std::chrono::steady_clock::now();
  const ExitStatus st = c.terminate(5s);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 4s);
  EXPECT_TRUE(st.signaled());
  EXPECT_EQ(st.signal(), SIGTERM);
}

TEST_F(ProcessTest, TerminateKillsAfterTheGracePeriod) {
  SpawnOptions o = sh("trap '' TERM; echo ready; while :; do sleep 0.05; done");
  Child c = Child::spawn(o);
  for (int i = 0; i < 200 && slurp(o.log).empty(); ++i) std::this_thread::sleep_for(10ms);
  const auto t0 = std::chrono::steady_clock::now();
  int killed = 0;
  Child* list[] = {&c};
  swarm::process::terminate_all(list, 0.3s, [&](const Child& k) { killed += k.pid() == c.pid(); });
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_GE(took, 0.25);
  EXPECT_LT(took, 3.0);
  EXPECT_EQ(killed, 1);
  ASSERT_TRUE(c.status());
  EXPECT_EQ(c.status()->signal(), SIGKILL);
}

TEST_F(ProcessTest, TerminateAllSharesOneGracePeriod) {
  std::vector<Child> children;
  for (int i = 0; i < 4; ++i) children.push_back(Child::spawn({.argv = {"/bin/sleep", "30"}}));
  std::vector<Child*> list;
  for (Child& c : children) list.push_back(&c);
  const auto t0 = std::chrono::steady_clock::now();
  swarm::process::terminate_all(list, 5s);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 4s);
  for (const Child& c : children) {
    ASSERT_TRUE(c.status());
    EXPECT_EQ(c.status()->signal(), SIGTERM);
  }
}

TEST_F(ProcessTest, ChildSignalsAtDefaultThoughParentIgnoresThem) {
  struct sigaction ign {
  }, old_int{}, old_term{};
  ign.sa_handler = SIG_IGN;
  sigemptyset(&ign.sa_mask);
  ::sigaction(SIGINT, &ign, &old_int);
  ::sigaction(SIGTERM, &ign, &old_term);
  SpawnOptions o = sh("grep '^SigIgn' /proc/$$/status");
  Child c = Child::spawn(o);
  c.wait();
  ::sigaction(SIGINT, &old_int, nullptr);
  ::sigaction(SIGTERM, &old_term, nullptr);
  const std::string line = slurp(o.log);
  ASSERT_EQ(line.rfind("SigIgn:", 0), 0u) << line;
  const unsigned long mask = std::stoul(line.substr(7), nullptr, 16);
  EXPECT_EQ(mask & ((1ul << (SIGINT - 1)) | (1ul << (SIGTERM - 1))), 0ul) << line;
}

TEST_F(ProcessTest, DestructorKillsAndReaps) {
  pid_t pid;
  {
    Child c = Child::spawn({.argv = {"/bin/sleep", "30"}});
    pid = c.pid();
    Child moved = std::move(c);
    EXPECT_FALSE(c.running());
    EXPECT_TRUE(moved.running());
  }
  EXPECT_NE(::kill(pid, 0), 0);  // gone and reaped (no zombie left to signal)
}

TEST_F(ProcessTest, SpawnFailures) {
  EXPECT_THROW(Child::spawn({.argv = {(dir_ / "nonexistent").string()}}), SpawnError);
  std::ofstream(dir_ / "not_executable") << "#!/bin/sh\n";
  try {
    Child::spawn({.argv = {(dir_ / "not_executable").string()}});
    FAIL() << "no exception";
  } catch (const SpawnError& e) {
    EXPECT_NE(std::string(e.what()).find("Permission denied"), std::string::npos) << e.what();
  }
  EXPECT_THROW(Child::spawn({.argv = {"/bin/true"}, .log = dir_ / "no_such_dir_file" / ""}), SpawnError);
  EXPECT_THROW(Child::spawn({}), std::invalid_argument);
  EXPECT_THROW(Child::spawn({.argv = {"/bin/true"}, .pass_fd = 1}), std::invalid_argument);
  // A relative name is not looked up on PATH.
  EXPECT_THROW(Child::spawn({.argv = {"true"}}), SpawnError);
}

TEST_F(ProcessTest, IsExecutable) {
  EXPECT_TRUE(swarm::process::is_executable("/bin/sh"));
  std::ofstream(dir_ / "plain") << "text\n";
  EXPECT_FALSE(swarm::process::is_executable(dir_ / "plain"));
  EXPECT_FALSE(swarm::process::is_executable(dir_));
  EXPECT_FALSE(swarm::process::is_executable(dir_ / "nothing"));
}

}  // namespace
