#pragma once
// Machine-readable progress of swarm-sim (`swarm-sim --progress-fd N`), read by the `swarm`
// launcher instead of its log (the log stays for humans). JSON lines: one JSON object per
// line, '\n'-terminated, written with one write(2) each; "event" says which:
//
//   {"event":"started","scenario":NAME,"uavs":N,"ticks":TOTAL,"mode":"lockstep"|"realtime","domain":D}
//   {"event":"joined","uav":ID,"pid":PID}        an agent is READY (first join or rejoin)
//   {"event":"all_joined","agents":N,"join_s":S} every agent joined; tick 0 is next
//   {"event":"tick","tick":K,"ticks":TOTAL,"t":T,"t_end":T_END,"ticks_per_s":R}
//                                                K of TOTAL ticks done, plant time T [s]; about
//                                                once a second, and after the last tick
//   {"event":"warning","message":TEXT}           what the log says at warning level
//   {"event":"finished","ticks":TOTAL,"wall_s":S,"ticks_per_s":R}   outputs written, exit 0 next
//
// Failures are not events: the exit status says them (common/exit_code.hpp), the log why.
// Readers ignore unknown events and keys (later additions).

#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>

namespace swarm {

/// Writes the events above to a file descriptor. Thread-safe. A reporter without a
/// descriptor (-1) does nothing; one whose reader has gone (EPIPE, no SIGPIPE raised) or
/// whose write fails stops writing, and the run goes on.
class ProgressReporter {
 public:
  /// Takes ownership of `fd` (closed by the destructor; FD_CLOEXEC is set); -1 = off.
  explicit ProgressReporter(int fd = -1);
  ~ProgressReporter();
  ProgressReporter(const ProgressReporter&) = delete;
  ProgressReporter& operator=(const ProgressReporter&) = delete;

  bool enabled() const;
  void started(std::string_view scenario, int uavs, std::int64_t ticks, std::string_view mode, int domain);
  void joined(int uav, std::int64_t pid);
  void all_joined(int agents, double join_s);
  void tick(std::int64_t done, std::int64_t total, double t, double t_end, double ticks_per_s);
  void warning(std::string_view message);
  void finished(std::int64_t ticks, double wall_s, double ticks_per_s);

 private:
  void write_line(std::string line);
  mutable std::mutex m_;
  int fd_;
};

/// True if `fd` is an open descriptor this process may pass to ProgressReporter (> 2).
bool progress_fd_usable(int fd);

/// One parsed line. Fields an event does not have keep their defaults.
struct ProgressEvent {
  std::string event;  ///< "started", "joined", ..., or an unknown name
  std::string scenario, mode, message;
  int uav = -1, uavs = 0, agents = 0, domain = 0;
  std::int64_t pid = 0, tick = 0, ticks = 0;
  double t = 0, t_end = 0, ticks_per_s = 0, join_s = 0, wall_s = 0;
};

/// Parses one line (without its '\n'). nullopt if it is not a JSON object with a string
/// "event", or a known key has the wrong type.
std::optional<ProgressEvent> parse_progress_line(std::string_view line);

}  // namespace swarm
