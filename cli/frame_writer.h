// Writes a sequence's frames on a thread of its own, so encoding and writing frame n overlap the
// rendering of frame n + 1.
//
// Jobs run one at a time in the order submitted (frames keep their order, names and bytes). At
// most `capacity` jobs are held, queued or running: submit() waits for room, so memory stays
// bounded for any sequence length. After a job throws, the rest are dropped and submit() and
// finish() rethrow that first error, so the program reports it as one line and exits non-zero.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>

namespace pbgi::cli {

class FrameWriter {
 public:
  explicit FrameWriter(std::size_t capacity = 2);
  // Runs what is still queued (frames already rendered are not lost), then joins.
  ~FrameWriter();
  FrameWriter(const FrameWriter&) = delete;
  FrameWriter& operator=(const FrameWriter&) = delete;

  // Queues `job`, first waiting while `capacity` jobs are held. Rethrows an earlier job's error.
  void submit(std::function<void()> job);
  // Waits until every job has run; rethrows the first job error.
  void finish();

 private:
  void loop();

  std::size_t capacity_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<std::function<void()>> queue_;
  bool running_job_ = false;
  bool stopping_ = false;
  std::exception_ptr error_;
  std::thread thread_;
};

}  // namespace pbgi::cli
