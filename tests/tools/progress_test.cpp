// swarm-sim's progress lines (sim/progress.hpp): written to a pipe and parsed back as the
// launcher does; a reader that went away stops the reporter, not the process (no SIGPIPE).
#include "sim/progress.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <string>
#include <vector>

namespace {

using swarm::parse_progress_line;
using swarm::ProgressReporter;

std::vector<std::string> read_lines(int fd) {
  std::string text;
  char buf[4096];
  ssize_t n;
  while ((n = ::read(fd, buf, sizeof buf)) > 0) text.append(buf, static_cast<std::size_t>(n));
  std::vector<std::string> lines;
  std::size_t pos = 0;
  for (std::size_t nl; (nl = text.find('\n', pos)) != std::string::npos; pos = nl + 1) {
    lines.push_back(text.substr(pos, nl - pos));
  }
  EXPECT_EQ(pos, text.size()) << "a line without its newline";
  return lines;
}

TEST(Progress, EventsRoundTrip) {
  int p[2];
  ASSERT_EQ(::pipe(p), 0);
  {
    ProgressReporter r(p[1]);
    EXPECT_TRUE(r.enabled());
    r.started("paper_fig5", 3, 2001, "lockstep", 7);
    r.joined(2, 4242);
    r.all_joined(3, 1.25);
    r.tick(150, 2001, 1.49, 20.0, 312.5);
    r.warning("agent 3 lost (liveliness expired) \"quoted\"\n");
    r.finished(2001, 6.5, 307.8);
  }  // closes the write end
  const auto lines = read_lines(p[0]);
  ::close(p[0]);
  ASSERT_EQ(lines.size(), 6u);
  std::vector<swarm::ProgressEvent> e;
  for (const auto& l : lines) {
    const auto ev = parse_progress_line(l);
    ASSERT_TRUE(ev) << l;
    e.push_back(*ev);
  }
  EXPECT_EQ(lines[1], R"({"event":"joined","pid":4242,"uav":2})");
  EXPECT_EQ(e[0].event, "started");
  EXPECT_EQ(e[0].scenario, "paper_fig5");
  EXPECT_EQ(e[0].uavs, 3);
  EXPECT_EQ(e[0].ticks, 2001);
  EXPECT_EQ(e[0].mode, "lockstep");
  EXPECT_EQ(e[0].domain, 7);
  EXPECT_EQ(e[1].event, "joined");
  EXPECT_EQ(e[1].uav, 2);
  EXPECT_EQ(e[1].pid, 4242);
  EXPECT_EQ(e[2].event, "all_joined");
  EXPECT_EQ(e[2].agents, 3);
  EXPECT_DOUBLE_EQ(e[2].join_s, 1.25);
  EXPECT_EQ(e[3].event, "tick");
  EXPECT_EQ(e[3].tick, 150);
  EXPECT_EQ(e[3].ticks, 2001);
  EXPECT_DOUBLE_EQ(e[3].t, 1.49);
  EXPECT_DOUBLE_EQ(e[3].t_end, 20.0);
  EXPECT_DOUBLE_EQ(e[3].ticks_per_s, 312.5);
  EXPECT_EQ(e[4].event, "warning");
  EXPECT_EQ(e[4].message, "agent 3 lost (liveliness expired) \"quoted\"\n");
  EXPECT_EQ(e[5].event, "finished");
  EXPECT_EQ(e[5].ticks, 2001);
  EXPECT_DOUBLE_EQ(e[5].wall_s, 6.5);
  EXPECT_DOUBLE_EQ(e[5].ticks_per_s, 307.8);
}

TEST(Progress, DisabledReporterDoesNothing) {
  ProgressReporter r;
  EXPECT_FALSE(r.enabled());
  r.tick(1, 2, 0.0, 1.0, 10.0);
  r.warning("nobody listens");
}

TEST(Progress, InvalidUtf8IsReplacedNotThrown) {
  int p[2];
  ASSERT_EQ(::pipe(p), 0);
  {
    ProgressReporter r(p[1]);
    r.warning("bad \xff byte");
  }
  const auto lines = read_lines(p[0]);
  ::close(p[0]);
  ASSERT_EQ(lines.size(), 1u);
  const auto ev = parse_progress_line(lines[0]);
  ASSERT_TRUE(ev);
  EXPECT_EQ(ev->message.substr(0, 4), "bad ");
}

TEST(Progress, ClosedReaderStopsTheReporterWithoutSigpipe) {
  int p[2];
  ASSERT_EQ(::pipe(p), 0);
  ::close(p[0]);
  ProgressReporter r(p[1]);
  r.tick(1, 10, 0.0, 0.1, 5.0);  // EPIPE: SIGPIPE would end this test process
  EXPECT_FALSE(r.enabled());
  r.tick(2, 10, 0.0, 0.1, 5.0);
  sigset_t pending;
  sigpending(&pending);
  EXPECT_EQ(sigismember(&pending, SIGPIPE), 0);
}

TEST(Progress, UsableDescriptors) {
  int p[2];
  ASSERT_EQ(::pipe(p), 0);
  EXPECT_TRUE(swarm::progress_fd_usable(p[1]));
  ::close(p[0]);
  ::close(p[1]);
  EXPECT_FALSE(swarm::progress_fd_usable(p[1]));
  EXPECT_FALSE(swarm::progress_fd_usable(1));
  EXPECT_FALSE(swarm::progress_fd_usable(-1));
}

TEST(Progress, ParserRefusesWhatIsNotAnEvent) {
  for (const char* bad : {"", "not json", "[1,2]", "{}", R"({"event":3})", R"({"event":"tick","tick":"x"})",
                          R"({"event":"tick","tick":1.5})", R"({"event":"warning","message":7})",
                          "[swarm-sim] t = 0.00 / 1.00 s"}) {
    EXPECT_FALSE(parse_progress_line(bad)) << bad;
  }
  const auto unknown = parse_progress_line(R"({"event":"later","extra":[1],"tick":3})");
  ASSERT_TRUE(unknown);  // unknown events and keys are for the reader to ignore
  EXPECT_EQ(unknown->event, "later");
  EXPECT_EQ(unknown->tick, 3);
}

}  // namespace
