// WorkerPool: a fixed set of threads that run one fork-join job at a time; the caller joins in.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace ptzcov::coverage {

class WorkerPool {
 public:
  explicit WorkerPool(int threads);  // total threads including the caller, >= 1
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  int threads() const noexcept { return static_cast<int>(workers_.size()) + 1; }

  // Runs task(i, slot) for i in 0 .. count - 1, each exactly once, spread over the threads;
  // `slot` in [0, threads()) names the running thread, so tasks can reuse per-thread scratch.
  // Returns when all are done; the first exception thrown by a task is rethrown here.
  using Task = std::function<void(std::size_t, int)>;
  void run(std::size_t count, const Task& task);

 private:
  void worker_loop(int slot);
  void drain(int slot);

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::condition_variable done_;
  const Task* task_ = nullptr;
  std::size_t count_ = 0;
  std::size_t next_ = 0;
  // Written under mutex_, and read without it by the threads that spin before they sleep.
  std::atomic<std::size_t> finished_{0};
  std::atomic<std::size_t> generation_{0};
  std::atomic<bool> stopping_{false};
  std::exception_ptr error_;
};

}  // namespace ptzcov::coverage
