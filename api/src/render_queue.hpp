// RenderQueue: where /coverage's heavy work runs. It has threads of its own, never the handler
// pool that /health, /state and the writes use, and a bounded number of jobs waiting; a request
// for a job already waiting or running joins it instead of rendering the same thing again.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "message.hpp"

namespace ptzcov::api {

// What /metrics shows of the queue.
struct RenderCounts {
  int pending = 0;           // requests admitted and not yet answered (joined ones too)
  std::int64_t refused = 0;  // submissions refused for a full queue
};

class RenderQueue {
 public:
  using Work = std::function<Response()>;  // may throw: the caller's Work maps errors itself
  using Reply = std::function<void(Response)>;

  // `capacity`: jobs waiting (not running) beyond which submit() refuses.
  RenderQueue(int threads, std::size_t capacity);
  ~RenderQueue();  // stop()
  RenderQueue(const RenderQueue&) = delete;
  RenderQueue& operator=(const RenderQueue&) = delete;

  struct Refusal {
    int retry_after_s;  // an estimate of when a place is free: the waiting work's duration
  };
  // Runs `work` for `key` on a render thread and calls `reply` with its response, once, on that
  // thread. A job of the same key that is waiting or running is joined instead (its response is
  // this one's). Refused, with nothing queued, when `capacity` jobs are already waiting.
  std::optional<Refusal> submit(const std::string& key, Work work, Reply reply);

  RenderCounts counts() const;
  std::size_t capacity() const noexcept { return capacity_; }

  // Answers the waiting jobs' replies with 503 "shutting down", waits for the running ones and
  // joins the threads. Later submissions are refused the same way. Safe to call twice.
  void stop();

 private:
  struct Job {
    std::string key;
    Work work;
    std::vector<Reply> replies;
  };
  void run();
  int retry_after_locked() const;

  const std::size_t capacity_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<std::shared_ptr<Job>> waiting_;
  std::vector<std::shared_ptr<Job>> running_;
  double seconds_per_job_ = 1.0;  // moving average of the jobs' durations
  RenderCounts counts_;
  bool stopping_ = false;
  std::vector<std::thread> threads_;
};

}  // namespace ptzcov::api
