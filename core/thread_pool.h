// A fixed pool of worker threads running index-parallel loops.
//
// Determinism contract: parallel_for(count, fn) calls fn(index, worker) exactly once for every
// index in [0, count). Which worker runs an index varies from run to run, so fn must write only
// to storage owned by its index (a tile, a block of samples) and never reduce across indices
// itself; callers reduce per-index results afterwards in index order. With that rule a result is
// the same for any thread count.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace pbgi {

class ThreadPool {
 public:
  // threads == 0 means std::thread::hardware_concurrency(). The calling thread takes part in
  // every loop, so a pool of N threads starts N - 1 workers.
  explicit ThreadPool(unsigned threads = 0);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  unsigned size() const { return thread_count_; }

  // Runs fn(index, worker) for index in [0, count), worker in [0, size()). Returns when all
  // indices are done. Not reentrant: fn must not call parallel_for on the same pool.
  void parallel_for(std::size_t count, const std::function<void(std::size_t index, unsigned worker)>& fn);

 private:
  void worker_loop(unsigned worker);
  void run_indices(unsigned worker);

  unsigned thread_count_;
  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::condition_variable done_;
  const std::function<void(std::size_t, unsigned)>* job_ = nullptr;
  std::size_t job_count_ = 0;
  std::size_t next_index_ = 0;
  std::size_t generation_ = 0;
  unsigned busy_workers_ = 0;
  bool stopping_ = false;
};

}  // namespace pbgi
