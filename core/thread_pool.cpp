#include "core/thread_pool.h"

#include <algorithm>

namespace pbgi {

ThreadPool::ThreadPool(unsigned threads) {
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  thread_count_ = threads;
  for (unsigned w = 1; w < threads; ++w) workers_.emplace_back([this, w] { worker_loop(w); });
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  for (auto& t : workers_) t.join();
}

// Claims indices one at a time under the lock: loops here are coarse (tiles, blocks of
// samples), so the lock is not a bottleneck and claiming stays simple.
void ThreadPool::run_indices(unsigned worker) {
  std::unique_lock lock(mutex_);
  while (job_ && next_index_ < job_count_) {
    std::size_t index = next_index_++;
    const auto* job = job_;
    lock.unlock();
    (*job)(index, worker);
    lock.lock();
  }
}

void ThreadPool::worker_loop(unsigned worker) {
  std::size_t seen_generation = 0;
  std::unique_lock lock(mutex_);
  for (;;) {
    wake_.wait(lock, [&] { return stopping_ || generation_ != seen_generation; });
    if (stopping_) return;
    seen_generation = generation_;
    ++busy_workers_;
    lock.unlock();
    run_indices(worker);
    lock.lock();
    if (--busy_workers_ == 0) done_.notify_all();
  }
}

void ThreadPool::parallel_for(std::size_t count, const std::function<void(std::size_t, unsigned)>& fn) {
  if (count == 0) return;
  {
    std::lock_guard lock(mutex_);
    job_ = &fn;
    job_count_ = count;
    next_index_ = 0;
    ++generation_;
  }
  wake_.notify_all();
  run_indices(0);
  std::unique_lock lock(mutex_);
  // All indices are claimed; wait for workers still finishing theirs.
  done_.wait(lock, [&] { return busy_workers_ == 0; });
  job_ = nullptr;
}

}  // namespace pbgi
