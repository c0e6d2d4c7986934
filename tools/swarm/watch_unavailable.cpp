// tools/swarm/watch.hpp in a build without Fast DDS (-DSWARM_BUILD_DDS=OFF): there is no
// topic to watch, and both entry points say so.
#include <stdexcept>

#include "tools/swarm/commands.hpp"
#include "tools/swarm/log.hpp"
#include "tools/swarm/watch.hpp"

namespace swarm::cli {

struct Watcher::Impl {};

Watcher::Watcher(const WatchOptions&) {
  throw std::runtime_error("this swarm was built without Fast DDS (-DSWARM_BUILD_DDS=OFF): no live view");
}
Watcher::~Watcher() = default;
std::string Watcher::url() const { return {}; }
std::shared_ptr<const viewer::LiveRun> Watcher::run() const { return nullptr; }
std::shared_ptr<const viewer::LiveRun> Watcher::wait_for_run(double, const std::atomic<bool>&) const { return nullptr; }
bool Watcher::run_over() const { return false; }
std::int64_t Watcher::requests() const { return 0; }

int watch_command(const WatchOptions&, const std::atomic<bool>&) {
  log().error("this swarm was built without Fast DDS (-DSWARM_BUILD_DDS=OFF): swarm watch needs it");
  return kExitFailure;
}

}  // namespace swarm::cli
