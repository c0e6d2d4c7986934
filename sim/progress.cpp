#include "sim/progress.hpp"

#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <ctime>
#include <nlohmann/json.hpp>
#include <type_traits>

namespace swarm {
namespace {

using nlohmann::json;

std::string to_line(const json& j) {
  // Invalid UTF-8 in a message is replaced, not thrown on.
  return j.dump(-1, ' ', false, json::error_handler_t::replace) + "\n";
}

/// write(2) of the whole buffer with SIGPIPE blocked in this thread, so that a closed reader
/// gives EPIPE instead of killing the process. Returns false on any error.
bool write_all_nosigpipe(int fd, const std::string& data) {
  sigset_t pipe_set, old_mask, pending;
  sigemptyset(&pipe_set);
  sigaddset(&pipe_set, SIGPIPE);
  sigpending(&pending);
  const bool was_pending = sigismember(&pending, SIGPIPE) == 1;
  pthread_sigmask(SIG_BLOCK, &pipe_set, &old_mask);
  bool ok = true;
  bool broken = false;
  std::size_t done = 0;
  while (done < data.size()) {
    const ssize_t n = ::write(fd, data.data() + done, data.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      broken = n < 0 && errno == EPIPE;
      ok = false;
      break;
    }
    done += static_cast<std::size_t>(n);
  }
  if (broken && !was_pending) {  // take back the SIGPIPE this write raised
    const timespec zero{0, 0};
    while (sigtimedwait(&pipe_set, nullptr, &zero) < 0 && errno == EINTR) {
    }
  }
  pthread_sigmask(SIG_SETMASK, &old_mask, nullptr);
  return ok;
}

template <class T>
bool take(const json& j, const char* key, T& out) {
  const auto it = j.find(key);
  if (it == j.end()) return true;
  if constexpr (std::is_same_v<T, std::string>) {
    if (!it->is_string()) return false;
  } else if constexpr (std::is_integral_v<T>) {
    if (!it->is_number_integer()) return false;
  } else {
    if (!it->is_number()) return false;
  }
  out = it->get<T>();
  return true;
}

}  // namespace

ProgressReporter::ProgressReporter(int fd) : fd_(fd) {
  if (fd_ >= 0) ::fcntl(fd_, F_SETFD, FD_CLOEXEC);
}

ProgressReporter::~ProgressReporter() {
  if (fd_ >= 0) ::close(fd_);
}

bool ProgressReporter::enabled() const {
  std::lock_guard lock(m_);
  return fd_ >= 0;
}

void ProgressReporter::write_line(std::string line) {
  std::lock_guard lock(m_);
  if (fd_ < 0) return;
  if (!write_all_nosigpipe(fd_, line)) {
    ::close(fd_);
    fd_ = -1;
  }
}

void ProgressReporter::started(std::string_view scenario, int uavs, std::int64_t ticks, std::string_view mode,
                               int domain) {
  if (!enabled()) return;
  write_line(to_line({{"event", "started"},
                      {"scenario", scenario},
                      {"uavs", uavs},
                      {"ticks", ticks},
                      {"mode", mode},
                      {"domain", domain}}));
}

void ProgressReporter::joined(int uav, std::int64_t pid) {
  if (!enabled()) return;
  write_line(to_line({{"event", "joined"}, {"uav", uav}, {"pid", pid}}));
}

void ProgressReporter::all_joined(int agents, double join_s) {
  if (!enabled()) return;
  write_line(to_line({{"event", "all_joined"}, {"agents", agents}, {"join_s", join_s}}));
}

void ProgressReporter::tick(std::int64_t done, std::int64_t total, double t, double t_end,
                            double ticks_per_s) {
  if (!enabled()) return;
  write_line(to_line({{"event", "tick"},
                      {"tick", done},
                      {"ticks", total},
                      {"t", t},
                      {"t_end", t_end},
                      {"ticks_per_s", ticks_per_s}}));
}

void ProgressReporter::warning(std::string_view message) {
  if (!enabled()) return;
  write_line(to_line({{"event", "warning"}, {"message", message}}));
}

void ProgressReporter::finished(std::int64_t ticks, double wall_s, double ticks_per_s) {
  if (!enabled()) return;
  write_line(
      to_line({{"event", "finished"}, {"ticks", ticks}, {"wall_s", wall_s}, {"ticks_per_s", ticks_per_s}}));
}

bool progress_fd_usable(int fd) { return fd > STDERR_FILENO && ::fcntl(fd, F_GETFD) != -1; }

std::optional<ProgressEvent> parse_progress_line(std::string_view line) {
  const json j = json::parse(line.begin(), line.end(), nullptr, false);
  if (!j.is_object()) return std::nullopt;
  ProgressEvent e;
  const auto ev = j.find("event");
  if (ev == j.end() || !ev->is_string()) return std::nullopt;
  e.event = ev->get<std::string>();
  const bool ok = take(j, "scenario", e.scenario) && take(j, "mode", e.mode) &&
                  take(j, "message", e.message) && take(j, "uav", e.uav) && take(j, "uavs", e.uavs) &&
                  take(j, "agents", e.agents) && take(j, "domain", e.domain) && take(j, "pid", e.pid) &&
                  take(j, "tick", e.tick) && take(j, "ticks", e.ticks) && take(j, "t", e.t) &&
                  take(j, "t_end", e.t_end) && take(j, "ticks_per_s", e.ticks_per_s) &&
                  take(j, "join_s", e.join_s) && take(j, "wall_s", e.wall_s);
  if (!ok) return std::nullopt;
  return e;
}

}  // namespace swarm
