#include "tests/support/wait.hpp"

#include <algorithm>
#include <stdexcept>
#include <thread>

namespace swarm::testing {

bool wait_until(const std::function<bool()>& condition, std::chrono::milliseconds timeout,
                std::chrono::milliseconds poll) {
  if (timeout.count() < 0) throw std::invalid_argument("wait_until: negative timeout");
  if (poll.count() <= 0) throw std::invalid_argument("wait_until: poll interval must be > 0");
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (true) {
    if (condition()) return true;
    const auto now = std::chrono::steady_clock::now();
    if (now >= deadline) return false;
    std::this_thread::sleep_for(
        std::min<std::chrono::steady_clock::duration>(poll, deadline - now));
  }
}

}  // namespace swarm::testing
