#include "common/worker_pool.hpp"

#include <stdexcept>
#include <string>
#include <utility>

namespace swarm {

namespace {
std::size_t chunk_begin(std::size_t n, int chunk, int chunks) {
  return n * static_cast<std::size_t>(chunk) / static_cast<std::size_t>(chunks);
}
}  // namespace

WorkerPool::WorkerPool(int threads) {
  if (threads < 1) {
    throw std::invalid_argument("WorkerPool: threads must be >= 1, got " + std::to_string(threads));
  }
  errors_.resize(static_cast<std::size_t>(threads));
  workers_.reserve(static_cast<std::size_t>(threads - 1));
  for (int c = 1; c < threads; ++c) workers_.emplace_back([this, c] { work(c); });
}

WorkerPool::~WorkerPool() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  start_cv_.notify_all();
  workers_.clear();  // jthread joins
}

int WorkerPool::hardware_threads() {
  const unsigned n = std::thread::hardware_concurrency();
  return n == 0 ? 1 : static_cast<int>(n);
}

void WorkerPool::work(int chunk) {
  std::uint64_t seen = 0;
  for (;;) {
    const ChunkFn* fn = nullptr;
    std::size_t n = 0;
    {
      std::unique_lock lock(mutex_);
      start_cv_.wait(lock, [&] { return stopping_ || generation_ != seen; });
      if (stopping_) return;
      seen = generation_;
      fn = fn_;
      n = n_;
    }
    const std::size_t begin = chunk_begin(n, chunk, size()), end = chunk_begin(n, chunk + 1, size());
    std::exception_ptr error;
    if (begin < end) {
      try {
        (*fn)(begin, end, chunk);
      } catch (...) {
        error = std::current_exception();
      }
    }
    std::lock_guard lock(mutex_);
    errors_[static_cast<std::size_t>(chunk)] = error;
    if (--pending_ == 0) done_cv_.notify_one();
  }
}

void WorkerPool::run(std::size_t n, const ChunkFn& fn, std::size_t min_parallel) {
  if (workers_.empty() || n < min_parallel) {
    if (n > 0) fn(0, n, 0);
    return;
  }
  {
    std::lock_guard lock(mutex_);
    fn_ = &fn;
    n_ = n;
    pending_ = static_cast<int>(workers_.size());
    ++generation_;
  }
  start_cv_.notify_all();
  std::exception_ptr first;
  try {
    fn(0, chunk_begin(n, 1, size()), 0);
  } catch (...) {
    first = std::current_exception();
  }
  std::unique_lock lock(mutex_);
  done_cv_.wait(lock, [&] { return pending_ == 0; });
  fn_ = nullptr;
  for (std::exception_ptr& e : errors_) {  // chunk order: the lowest-numbered failure wins
    if (e && !first) first = e;
    e = nullptr;
  }
  if (first) std::rethrow_exception(first);
}

void for_chunks(WorkerPool* pool, std::size_t n, const WorkerPool::ChunkFn& fn,
                std::size_t min_parallel) {
  if (pool != nullptr) {
    pool->run(n, fn, min_parallel);
  } else if (n > 0) {
    fn(0, n, 0);
  }
}

}  // namespace swarm
