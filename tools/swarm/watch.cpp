#include "tools/swarm/watch.hpp"

#include <chrono>
#include <condition_variable>
#include <fastdds/dds/core/status/SubscriptionMatchedStatus.hpp>
#include <functional>
#include <mutex>
#include <thread>

#include "idl/swarm_msgs.h"
#include "middleware/conversions.hpp"
#include "middleware/dds_node.hpp"
#include "tools/swarm/commands.hpp"
#include "tools/swarm/log.hpp"
#include "viewer/live_server.hpp"

namespace swarm::cli {

namespace fdds = eprosima::fastdds::dds;
using Clock = std::chrono::steady_clock;

namespace {

/// ScenarioInfo samples, and whether its writer (the sim) is still matched.
class InfoListener : public middleware::SampleListener<msgs::ScenarioInfo> {
 public:
  std::function<void(int current)> on_matched;
  void on_subscription_matched(fdds::DataReader*, const fdds::SubscriptionMatchedStatus& st) override {
    if (on_matched) on_matched(st.current_count);
  }
};

viewer::LiveSample from_msg(const msgs::Telemetry& t) {
  viewer::LiveSample s;
  s.run_id = t.run_id();
  s.tick = t.tick();
  s.uavs.reserve(t.uavs().size());
  for (const msgs::TelemetryUav& u : t.uavs()) {
    s.uavs.push_back({.id = u.uav_id(), .x = u.rx(), .y = u.ry(), .z = u.rz(), .theta = u.theta(),
                      .gamma_x = u.gamma_x(), .gamma_y = u.gamma_y(), .target_index = u.assigned_target(),
                      .status = middleware::from_msg(u.status()), .failsafe = u.failsafe()});
  }
  return s;
}

}  // namespace

struct Watcher::Impl {
  explicit Impl(const WatchOptions& o) : options(o), server(o.port) {}

  void on_info(const msgs::ScenarioInfo& info) {
    std::lock_guard lock(m);
    if (run) return;  // the first run seen is the one followed
    try {
      middleware::RunDescription d = middleware::from_scenario_info(info);
      const std::string name = d.scenario.name;
      const std::size_t n = d.scenario.uavs.size();
      run = std::make_shared<viewer::LiveRun>(std::move(d.scenario), d.run_id,
                                              std::string(middleware::to_string(d.mode)),
                                              static_cast<int>(options.transport.domain_id));
      server.serve(run);
      if (!options.quiet) {
        log().info("watching run {:x}: scenario {} ({} UAVs, {}) on domain {}", d.run_id, name, n,
                   middleware::to_string(d.mode), options.transport.domain_id);
      }
    } catch (const std::exception& e) {
      log().warn("ignoring a swarm/scenario_info sample that cannot be used: {}", e.what());
    }
    cv.notify_all();
  }

  void on_status(const msgs::RunStatus& st) {
    const auto r = current();
    if (!r || st.run_id() != r->run_id()) return;
    if (st.phase() == msgs::RUN_FINISHED) {
      r->set_phase(viewer::LivePhase::kFinished);
      if (!options.quiet) log().info("the run has finished (last sample: tick {})", r->newest_tick());
    } else if (st.phase() == msgs::RUN_RUNNING && r->phase() == viewer::LivePhase::kGathering) {
      r->set_phase(viewer::LivePhase::kRunning);
    }
    cv.notify_all();
  }

  void on_info_matched(int current_count) {
    const auto r = current();
    if (!r || current_count > 0) return;
    if (r->phase() != viewer::LivePhase::kFinished) {
      r->set_phase(viewer::LivePhase::kSimGone);
      log().warn("the sim of run {:x} has gone before the run finished", r->run_id());
    }
    cv.notify_all();
  }

  void on_telemetry(const msgs::Telemetry& t) {
    if (const auto r = current()) r->add(from_msg(t));
  }

  std::shared_ptr<viewer::LiveRun> current() const {
    std::lock_guard lock(m);
    return run;
  }

  void start_dds() {
    info_listener.on_sample = [this](const msgs::ScenarioInfo& i, const fdds::SampleInfo&) { on_info(i); };
    info_listener.on_matched = [this](int c) { on_info_matched(c); };
    status_listener.on_sample = [this](const msgs::RunStatus& s, const fdds::SampleInfo&) { on_status(s); };
    telemetry_listener.on_sample = [this](const msgs::Telemetry& t, const fdds::SampleInfo&) { on_telemetry(t); };
    node = std::make_unique<middleware::DdsNode>("swarm-watch", options.transport);
    // One instance each; these rows' QoS is the same in both modes.
    const middleware::QosSizing sizing{1, middleware::RunMode::kLockstep, 0};
    node->make_reader(middleware::TopicId::kScenarioInfo, sizing, &info_listener);
    node->make_reader(middleware::TopicId::kRunStatus, sizing, &status_listener);
    node->make_reader(middleware::TopicId::kTelemetry, sizing, &telemetry_listener);
  }

  WatchOptions options;
  viewer::LiveServer server;  // first: the port is taken before anything else happens
  mutable std::mutex m;
  mutable std::condition_variable cv;
  std::shared_ptr<viewer::LiveRun> run;
  // The listeners outlive the node (and so its readers).
  InfoListener info_listener;
  middleware::SampleListener<msgs::RunStatus> status_listener;
  middleware::SampleListener<msgs::Telemetry> telemetry_listener;
  std::unique_ptr<middleware::DdsNode> node;
};

Watcher::Watcher(const WatchOptions& options) : impl_(std::make_unique<Impl>(options)) {
  impl_->server.set_waiting_message("waiting for a swarm on DDS domain " +
                                    std::to_string(options.transport.domain_id) + " (" +
                                    middleware::describe(options.transport) + ")");
  impl_->start_dds();
}

Watcher::~Watcher() {
  if (impl_) impl_->node.reset();  // no listener call after this
}

std::string Watcher::url() const { return impl_->server.url(); }
std::shared_ptr<const viewer::LiveRun> Watcher::run() const { return impl_->current(); }
std::int64_t Watcher::requests() const { return impl_->server.requests(); }

std::shared_ptr<const viewer::LiveRun> Watcher::wait_for_run(double timeout_s, const std::atomic<bool>& stop) const {
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(timeout_s));
  std::unique_lock lock(impl_->m);
  while (!impl_->run && !stop.load() && Clock::now() < deadline) {
    impl_->cv.wait_for(lock, std::chrono::milliseconds(50));
  }
  return impl_->run;
}

bool Watcher::run_over() const {
  const auto r = impl_->current();
  return r && (r->phase() == viewer::LivePhase::kFinished || r->phase() == viewer::LivePhase::kSimGone);
}

int watch_command(const WatchOptions& options, const std::atomic<bool>& stop) {
  try {
    middleware::validate(options.transport);
  } catch (const middleware::TransportError& e) {
    log().error("{}", e.what());
    return kExitBadInput;
  }
  std::unique_ptr<Watcher> watcher;
  try {
    watcher = std::make_unique<Watcher>(options);
  } catch (const viewer::PortError& e) {
    log().error("{} (--port 0 picks a free port)", e.what());
    return kExitBadInput;
  } catch (const middleware::TransportError& e) {
    log().error("{}", e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    log().error("cannot start watching: {}", e.what());
    return kExitFailure;
  }
  log().info("live view: {} (waiting up to {} s for a swarm on domain {})", watcher->url(), options.wait_s,
             options.transport.domain_id);
  if (!watcher->wait_for_run(options.wait_s, stop)) {
    if (stop.load()) return kExitOk;
    log().error(
        "no swarm on DDS domain {}: nothing published swarm/scenario_info within {} s (is a swarm "
        "running? same --domain and --dds-* flags as the swarm?)",
        options.transport.domain_id, options.wait_s);
    return kExitFailure;
  }
  auto over_since = Clock::time_point{};
  while (!stop.load()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    if (options.linger_s < 0 || !watcher->run_over()) continue;
    if (over_since == Clock::time_point{}) over_since = Clock::now();
    if (std::chrono::duration<double>(Clock::now() - over_since).count() >= options.linger_s) break;
  }
  return kExitOk;
}

}  // namespace swarm::cli
