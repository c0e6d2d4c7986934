#pragma once
// A fixed pool of threads for splitting per-vehicle work of one tick across cores, with a
// result that does not depend on the thread count: run() hands out contiguous index chunks
// and each index is expected to write only its own outputs (anything combined is combined
// by the caller, in index order, after run() returns).

#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace swarm {

class WorkerPool {
 public:
  /// fn(begin, end, chunk): process indices [begin, end); chunk in [0, size()).
  using ChunkFn = std::function<void(std::size_t begin, std::size_t end, int chunk)>;

  /// threads >= 1 (the calling thread counts as one: threads - 1 workers are started).
  /// Throws std::invalid_argument for threads < 1.
  explicit WorkerPool(int threads);
  ~WorkerPool();  // joins the workers
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  int size() const { return static_cast<int>(workers_.size()) + 1; }

  /// Splits [0, n) into size() contiguous chunks, chunk c = [n c / T, n (c + 1) / T), runs
  /// fn on every non-empty chunk (chunk 0 on the calling thread) and returns when all are
  /// done. If chunks throw, rethrows the exception of the lowest-numbered one. n below
  /// `min_parallel` runs as one chunk on the calling thread. Not reentrant.
  void run(std::size_t n, const ChunkFn& fn, std::size_t min_parallel = 64);

  /// The hardware's thread count (std::thread::hardware_concurrency(), at least 1).
  static int hardware_threads();

 private:
  void work(int chunk);

  std::vector<std::jthread> workers_;
  std::mutex mutex_;
  std::condition_variable start_cv_, done_cv_;
  const ChunkFn* fn_ = nullptr;
  std::size_t n_ = 0;
  std::uint64_t generation_ = 0;
  int pending_ = 0;
  bool stopping_ = false;
  std::vector<std::exception_ptr> errors_;
};

/// Runs fn over [0, n) on `pool`, or as one chunk on this thread when pool is null.
void for_chunks(WorkerPool* pool, std::size_t n, const WorkerPool::ChunkFn& fn,
                std::size_t min_parallel = 64);

}  // namespace swarm
