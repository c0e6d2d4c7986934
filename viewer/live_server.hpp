#pragma once
// The live view's HTTP server (cpp-httplib; docs/viewer.md "Live view"). It listens on
// 127.0.0.1 only (never another address) and answers, from its own threads:
//   GET /                       the page of the run being served (viewer/live_run.hpp), or,
//                               before there is one, a small page that says what it waits for
//                               and reloads itself every second
//   GET /live.json?after=S&events=E   LiveRun::poll_json(S, E); 503 before there is a run
// Anything else is 404; a request whose Host header is not 127.0.0.1:PORT or localhost:PORT is
// refused (403), so a web page elsewhere cannot read the swarm through a rebound DNS name.
// Each browser polls on its own; a closed browser simply stops asking (it costs nothing).

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>

#include "viewer/live_run.hpp"

namespace httplib {
class Server;
}

namespace swarm::viewer {

/// The port cannot be listened on (in use, or not allowed).
class PortError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class LiveServer {
 public:
  /// Binds 127.0.0.1:port (0 = a free port the kernel picks) and starts serving the waiting
  /// page. Throws PortError naming the port and the reason (e.g. "in use").
  explicit LiveServer(int port);
  ~LiveServer();  ///< stops listening and joins the server's threads
  LiveServer(const LiveServer&) = delete;
  LiveServer& operator=(const LiveServer&) = delete;

  int port() const { return port_; }
  /// "http://127.0.0.1:PORT/"
  std::string url() const;
  /// Serve `run` from now on (thread-safe).
  void serve(std::shared_ptr<const LiveRun> run);
  /// The waiting page's text (thread-safe).
  void set_waiting_message(const std::string& text);
  /// Requests answered so far (any route).
  std::int64_t requests() const { return requests_.load(); }

 private:
  std::shared_ptr<const LiveRun> run() const;
  std::string waiting_message() const;
  bool host_allowed(const std::string& host) const;

  std::unique_ptr<httplib::Server> server_;
  int port_ = 0;
  std::thread thread_;
  std::atomic<bool> listen_returned_{false};
  mutable std::mutex m_;
  std::shared_ptr<const LiveRun> run_;
  std::string waiting_ = "waiting for the swarm";
  std::atomic<std::int64_t> requests_{0};
};

}  // namespace swarm::viewer
