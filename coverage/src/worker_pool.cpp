#include "worker_pool.hpp"

#include <chrono>

namespace ptzcov::coverage {
namespace {

// Jobs come back to back (a diagram's passes, the law's iterations), a few tenths of a
// millisecond apart on small sites, where a sleeping thread's wake-up was a tenth of the time.
// So a thread that waits first yields for this long, then sleeps on the condition variable.
constexpr auto kSpin = std::chrono::microseconds(100);

template <class Ready>
bool spin_until(Ready ready) {
  const auto end = std::chrono::steady_clock::now() + kSpin;
  do {
    if (ready()) return true;
    std::this_thread::yield();
  } while (std::chrono::steady_clock::now() < end);
  return ready();
}

}  // namespace

WorkerPool::WorkerPool(int threads) {
  for (int t = 1; t < threads; ++t) workers_.emplace_back([this, t] { worker_loop(t); });
}

WorkerPool::~WorkerPool() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  for (auto& w : workers_) w.join();
}

void WorkerPool::run(std::size_t count, const Task& task) {
  if (count == 0) return;
  {
    std::lock_guard lock(mutex_);
    task_ = &task;
    count_ = count;
    next_ = 0;
    finished_ = 0;
    error_ = nullptr;
    ++generation_;
  }
  wake_.notify_all();
  drain(0);
  spin_until([&] { return finished_.load() == count; });
  std::unique_lock lock(mutex_);
  done_.wait(lock, [this] { return finished_ == count_; });
  task_ = nullptr;
  if (error_) std::rethrow_exception(error_);
}

// Claims tasks until none are left; shared by the caller and the workers.
void WorkerPool::drain(int slot) {
  std::unique_lock lock(mutex_);
  while (task_ != nullptr && next_ < count_) {
    const std::size_t index = next_++;
    const auto* task = task_;
    lock.unlock();
    std::exception_ptr error;
    try {
      (*task)(index, slot);
    } catch (...) {
      error = std::current_exception();
    }
    lock.lock();
    if (error && !error_) error_ = error;
    if (++finished_ == count_) done_.notify_all();
  }
}

void WorkerPool::worker_loop(int slot) {
  std::size_t seen = 0;
  for (;;) {
    const auto woken = [&] { return stopping_ || generation_ != seen; };
    if (!spin_until(woken)) {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, woken);
    }
    {
      std::lock_guard lock(mutex_);
      if (stopping_) return;
      seen = generation_;
    }
    drain(slot);
  }
}

}  // namespace ptzcov::coverage
