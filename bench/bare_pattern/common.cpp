#include <algorithm>
#include <cstdlib>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <stdexcept>

#include "bench/bare_pattern/bare_pattern.hpp"

namespace swarm::bench::bare {

namespace fdds = eprosima::fastdds::dds;

std::atomic<bool> g_stop{false};

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

PoseFanout parse_fanout(const std::string& s) {
  PoseFanout f;
  f.text = s;
  if (s == "all") return f;
  const std::string digits = s.rfind("grid:", 0) == 0 ? s.substr(5) : std::string();
  if (digits.empty() || digits.size() > 6 ||
      !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; }) ||
      std::stoi(digits) < 1) {
    throw std::invalid_argument("--pose-peers: expected all | grid:COLUMNS (COLUMNS >= 1), got '" + s + "'");
  }
  f.grid_columns = std::stoi(digits);
  return f;
}

std::vector<int> pose_peers(const PoseFanout& f, int n, int id) {
  std::vector<int> peers;
  const int cols = f.grid_columns;
  for (int j = 1; j <= n; ++j) {
    if (j == id) continue;
    if (cols == 0 || (std::abs((j - 1) / cols - (id - 1) / cols) <= 1 &&
                      std::abs((j - 1) % cols - (id - 1) % cols) <= 1)) {
      peers.push_back(j);
    }
  }
  return peers;
}

bool pose_needed(const PoseFanout& f, int n, int id) {
  for (int j = 1; j <= n; ++j) {
    if (j == id) continue;
    const auto p = pose_peers(f, n, j);
    if (std::binary_search(p.begin(), p.end(), id)) return true;
  }
  return false;
}

std::vector<std::string> child_args(const Options& o) {
  std::vector<std::string> a = {"--n",
                                std::to_string(o.n),
                                "--ticks",
                                std::to_string(o.ticks),
                                "--targets",
                                std::to_string(o.targets),
                                "--pose-peers",
                                o.fanout_text,
                                "--domain",
                                std::to_string(o.transport.domain_id),
                                "--join-timeout",
                                std::to_string(o.join_timeout_s),
                                "--stall-timeout",
                                std::to_string(o.stall_timeout_s),
                                "--dds-max-participants",
                                std::to_string(o.transport.max_participants_per_host)};
  if (!o.schedule_file.empty()) a.insert(a.end(), {"--pose-schedule", o.schedule_file});
  if (o.status_mesh) a.push_back("--status-mesh");
  if (o.transport.shared_memory) a.push_back("--dds-shm");
  a.insert(a.end(), {"--heartbeat-period", std::to_string(o.heartbeat_period_s)});
  if (o.transport.discovery == mw::Discovery::kServer) a.insert(a.end(), {"--dds-discovery", "server"});
  if (o.transport.socket_buffer_bytes != 0) {
    a.insert(a.end(), {"--dds-socket-buffer", std::to_string(o.transport.socket_buffer_bytes)});
  }
  return a;
}

int matched(fdds::DataWriter* w) {
  fdds::PublicationMatchedStatus st;
  return w->get_publication_matched_status(st) == ReturnCode_t::RETCODE_OK ? st.current_count : -1;
}

int matched(fdds::DataReader* r) {
  fdds::SubscriptionMatchedStatus st;
  return r->get_subscription_matched_status(st) == ReturnCode_t::RETCODE_OK ? st.current_count : -1;
}

}  // namespace swarm::bench::bare
