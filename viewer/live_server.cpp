#include "viewer/live_server.hpp"

#include <arpa/inet.h>
#include <httplib.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>

namespace swarm::viewer {

namespace {

constexpr int kServerThreads = 16;   // concurrent connections served (keep-alive included)
constexpr time_t kKeepAliveS = 2;    // an idle connection frees its thread after this

std::string html_escape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '&': out += "&amp;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

// Why 127.0.0.1:port cannot be bound (errno text), probed with a socket of our own.
std::string bind_failure(int port) {
  const int s = ::socket(AF_INET, SOCK_STREAM, 0);
  if (s < 0) return std::strerror(errno);
  const int yes = 1;
  ::setsockopt(s, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  std::string why = "unknown reason";
  if (::bind(s, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
    why = errno == EADDRINUSE ? std::string("in use") : std::string(std::strerror(errno));
  } else if (::listen(s, 1) != 0) {
    why = errno == EADDRINUSE ? std::string("in use") : std::string(std::strerror(errno));
  }
  ::close(s);
  return why;
}

}  // namespace

LiveServer::LiveServer(int port) : server_(std::make_unique<httplib::Server>()) {
  if (port < 0 || port > 65535) throw PortError("port " + std::to_string(port) + " is not 0..65535");
  httplib::Server& svr = *server_;
  // SO_REUSEADDR only: httplib's default SO_REUSEPORT would let a second server share a
  // port that is in use instead of failing.
  svr.set_socket_options([](socket_t s) {
    const int yes = 1;
    ::setsockopt(s, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  });
  svr.new_task_queue = [] { return new httplib::ThreadPool(kServerThreads); };
  svr.set_keep_alive_timeout(kKeepAliveS);
  svr.set_keep_alive_max_count(1000);
  svr.set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) {
    ++requests_;
    res.set_header("Cache-Control", "no-store");
    if (host_allowed(req.get_header_value("Host"))) return httplib::Server::HandlerResponse::Unhandled;
    res.status = 403;
    res.set_content("forbidden: the live view answers only to 127.0.0.1 / localhost\n", "text/plain");
    return httplib::Server::HandlerResponse::Handled;
  });
  svr.Get("/", [this](const httplib::Request&, httplib::Response& res) {
    if (const auto r = run()) {
      res.set_content(r->page(), "text/html; charset=utf-8");
      return;
    }
    const std::string text = html_escape(waiting_message());
    res.set_content("<!DOCTYPE html><html><head><meta charset=\"utf-8\"><meta http-equiv=\"refresh\" content=\"1\">"
                    "<title>dds-swarm live view</title></head><body style=\"font:14px sans-serif;padding:20px\">"
                    "<h1 style=\"font-size:16px\">dds-swarm live view</h1><p id=\"waiting\">" + text +
                        "</p></body></html>",
                    "text/html; charset=utf-8");
  });
  svr.Get("/live.json", [this](const httplib::Request& req, httplib::Response& res) {
    const auto r = run();
    if (!r) {
      res.status = 503;
      res.set_content("{\"status\":{\"phase\":\"waiting\"}}", "application/json");
      return;
    }
    auto number = [&](const char* key) -> std::int64_t {
      if (!req.has_param(key)) return 0;
      try {
        return std::stoll(req.get_param_value(key));
      } catch (const std::exception&) {
        return 0;
      }
    };
    res.set_content(r->poll_json(number("after"), number("events")), "application/json");
  });
  if (port == 0) {
    port_ = svr.bind_to_any_port("127.0.0.1");
    if (port_ <= 0) throw PortError("cannot listen on any port of 127.0.0.1");
  } else {
    if (!svr.bind_to_port("127.0.0.1", port)) {
      throw PortError("cannot listen on 127.0.0.1:" + std::to_string(port) + ": " + bind_failure(port));
    }
    port_ = port;
  }
  thread_ = std::thread([this] {
    server_->listen_after_bind();
    listen_returned_ = true;
  });
}

LiveServer::~LiveServer() {
  // httplib's stop() does nothing before its listen loop runs: wait for that first.
  while (!server_->is_running() && !listen_returned_) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  server_->stop();
  if (thread_.joinable()) thread_.join();
}

std::string LiveServer::url() const { return "http://127.0.0.1:" + std::to_string(port_) + "/"; }

void LiveServer::serve(std::shared_ptr<const LiveRun> run) {
  std::lock_guard lock(m_);
  run_ = std::move(run);
}

void LiveServer::set_waiting_message(const std::string& text) {
  std::lock_guard lock(m_);
  waiting_ = text;
}

std::shared_ptr<const LiveRun> LiveServer::run() const {
  std::lock_guard lock(m_);
  return run_;
}

std::string LiveServer::waiting_message() const {
  std::lock_guard lock(m_);
  return waiting_;
}

bool LiveServer::host_allowed(const std::string& host) const {
  const std::string p = ":" + std::to_string(port_);
  return host == "127.0.0.1" + p || host == "localhost" + p;
}

}  // namespace swarm::viewer
