// Public API (docs/library.md): the pool every render call runs on.
//
// A fixed pool of worker threads running index-parallel loops.
//
// Determinism contract: parallel_for(count, fn) calls fn(index, worker) exactly once for every
// index in [0, count). Which worker runs an index varies from run to run, so fn must write only
// to storage owned by its index (a tile, a block of samples) and never reduce across indices
// itself; callers reduce per-index results afterwards in index order. With that rule a result is
// the same for any thread count.
//
// Latency. A frame of the solver is a few short loops a few milliseconds long (gi/jacobi.h), so
// what a loop costs beyond its work matters: indices are claimed with one atomic add (a mutex
// there sent a thread that found it taken to sleep in the kernel, tens of microseconds on a
// virtual machine), and a worker that finishes a loop, and the caller waiting for the last
// index, spin for a short while (kSpin) before they sleep, so that the next loop, or the end of
// this one, does not wait for a thread to be woken.
#pragma once

#include <atomic>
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
  // One loop, on the caller's stack while parallel_for runs
  struct Job {
    const std::function<void(std::size_t, unsigned)>* fn;
    std::size_t count;
    std::atomic<std::size_t> next{0};  // the next index to claim
    std::atomic<std::size_t> done{0};  // indices whose fn returned
  };
  void worker_loop(unsigned worker);
  static void run_indices(Job& job, unsigned worker);

  unsigned thread_count_;
  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_;  // a new job, or stopping
  std::condition_variable done_;  // the current job's last index done
  // Written under mutex_ (so that a worker about to sleep sees them), read by spinning workers
  std::atomic<std::size_t> generation_{0};
  std::atomic<bool> stopping_{false};
  Job* job_ = nullptr;               // under mutex_
  std::atomic<unsigned> holders_{0};  // workers that took job_ and may still read it
};

}  // namespace pbgi
