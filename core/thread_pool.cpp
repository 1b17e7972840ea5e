#include "core/thread_pool.h"

#include <algorithm>
#include <chrono>

namespace pbgi {
namespace {

// How long a worker waits for the next loop, and the caller for a loop's last index, before
// sleeping: longer than the serial work between a solver's loops (a tenth of a millisecond or
// two), short enough that an idle pool gives its cores back at once.
constexpr std::chrono::microseconds kSpin{250};

void cpu_relax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#elif defined(__aarch64__)
  asm volatile("yield");
#endif
}

// Spins until done() or kSpin has passed; whether done() became true
template <class Done>
bool spin_until(Done&& done) {
  const auto deadline = std::chrono::steady_clock::now() + kSpin;
  for (;;) {
    for (int i = 0; i < 64; ++i) {
      if (done()) return true;
      cpu_relax();
    }
    if (std::chrono::steady_clock::now() >= deadline) return done();
  }
}

}  // namespace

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

void ThreadPool::run_indices(Job& job, unsigned worker) {
  for (;;) {
    const std::size_t index = job.next.fetch_add(1, std::memory_order_relaxed);
    if (index >= job.count) return;
    (*job.fn)(index, worker);
    // (release: what fn wrote is visible to the caller once it sees the count)
    job.done.fetch_add(1, std::memory_order_release);
  }
}

void ThreadPool::worker_loop(unsigned worker) {
  std::size_t seen_generation = 0;
  for (;;) {
    spin_until([&] { return generation_.load(std::memory_order_acquire) != seen_generation || stopping_.load(); });
    std::unique_lock lock(mutex_);
    wake_.wait(lock, [&] { return stopping_ || generation_ != seen_generation; });
    if (stopping_) return;
    seen_generation = generation_;
    Job* job = job_;
    if (!job) continue;  // (that loop is over already)
    holders_.fetch_add(1, std::memory_order_relaxed);
    lock.unlock();
    run_indices(*job, worker);
    // The last index wakes a caller that went to sleep waiting for it
    const bool last = job->done.load(std::memory_order_acquire) == job->count;
    holders_.fetch_sub(1, std::memory_order_release);
    if (last) {
      std::lock_guard relock(mutex_);
      done_.notify_all();
    }
  }
}

void ThreadPool::parallel_for(std::size_t count, const std::function<void(std::size_t, unsigned)>& fn) {
  if (count == 0) return;
  Job job{&fn, count};
  if (workers_.empty()) {
    run_indices(job, 0);
    return;
  }
  {
    std::lock_guard lock(mutex_);
    job_ = &job;
    generation_.fetch_add(1, std::memory_order_release);
  }
  wake_.notify_all();
  run_indices(job, 0);
  // Every index done and no worker still holding the job (which lives on this stack): the
  // holders are checked under the mutex, where a worker takes the job
  auto finished = [&] {
    return job.done.load(std::memory_order_acquire) == count && holders_.load(std::memory_order_acquire) == 0;
  };
  for (;;) {
    if (!spin_until(finished)) {
      std::unique_lock lock(mutex_);
      done_.wait_for(lock, std::chrono::milliseconds(1), [&] { return job.done.load(std::memory_order_acquire) == count; });
    }
    std::lock_guard lock(mutex_);
    if (finished()) {
      job_ = nullptr;
      return;
    }
  }
}

}  // namespace pbgi
