#include "middleware/liveliness_keeper.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <map>
#include <mutex>
#include <stdexcept>
#include <thread>

namespace swarm::middleware {

namespace fdds = eprosima::fastdds::dds;

struct LivelinessKeeper::Impl {
  using Clock = std::chrono::steady_clock;
  std::chrono::nanoseconds period;
  mutable std::mutex m;
  std::condition_variable cv;
  bool stop = false;
  std::map<fdds::DataWriter*, Clock::time_point> last;  // last write or assertion
  std::atomic<std::uint64_t> count{0};
  std::thread thread;

  void run() {
    std::unique_lock lock(m);
    while (!stop) {
      const auto now = Clock::now();
      auto next = now + period;
      for (auto& [writer, t] : last) {
        if (now - t >= period) {
          writer->assert_liveliness();  // under the lock: remove() cannot race with it
          t = now;
          ++count;
        }
        next = std::min(next, t + period);
      }
      cv.wait_until(lock, next, [this] { return stop; });
    }
  }
};

LivelinessKeeper::LivelinessKeeper(double period_s) : impl_(std::make_unique<Impl>()) {
  if (!(period_s > 0.0) || !std::isfinite(period_s)) {
    throw std::invalid_argument("LivelinessKeeper period must be finite and > 0");
  }
  impl_->period = std::chrono::duration_cast<std::chrono::nanoseconds>(
      std::chrono::duration<double>(period_s));
  impl_->thread = std::thread([this] { impl_->run(); });
}

LivelinessKeeper::~LivelinessKeeper() {
  {
    std::lock_guard lock(impl_->m);
    impl_->stop = true;
  }
  impl_->cv.notify_all();
  impl_->thread.join();
}

void LivelinessKeeper::add(fdds::DataWriter* writer) {
  if (writer == nullptr) return;
  std::lock_guard lock(impl_->m);
  impl_->last.emplace(writer, Impl::Clock::time_point{});  // assert at once
  impl_->cv.notify_all();
}

void LivelinessKeeper::remove(fdds::DataWriter* writer) {
  std::lock_guard lock(impl_->m);
  impl_->last.erase(writer);
}

void LivelinessKeeper::note_write(fdds::DataWriter* writer) {
  std::lock_guard lock(impl_->m);
  if (auto it = impl_->last.find(writer); it != impl_->last.end()) {
    it->second = Impl::Clock::now();
  }
}

std::uint64_t LivelinessKeeper::assertions() const { return impl_->count.load(); }

}  // namespace swarm::middleware
