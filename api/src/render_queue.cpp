#include "render_queue.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "errors.hpp"
#include "ptzcov/daemon/log.hpp"

namespace ptzcov::api {

namespace {

constexpr int kMaxRetryAfterS = 60;

Response shutting_down() {
  return error_response(503, "unavailable", "the server is shutting down");
}

}  // namespace

RenderQueue::RenderQueue(int threads, std::size_t capacity) : capacity_(capacity) {
  for (int i = 0; i < std::max(1, threads); ++i) threads_.emplace_back([this] { run(); });
}

RenderQueue::~RenderQueue() {
  stop();
}

std::optional<RenderQueue::Refusal> RenderQueue::submit(const std::string& key, Work work,
                                                        Reply reply) {
  std::unique_lock lock(mutex_);
  if (stopping_) {
    lock.unlock();
    reply(shutting_down());
    return std::nullopt;
  }
  const auto same = [&](const std::shared_ptr<Job>& j) { return j->key == key; };
  std::shared_ptr<Job> job;
  if (const auto r = std::find_if(running_.begin(), running_.end(), same); r != running_.end()) {
    job = *r;
  } else if (const auto w = std::find_if(waiting_.begin(), waiting_.end(), same);
             w != waiting_.end()) {
    job = *w;
  }
  if (job) {
    job->replies.push_back(std::move(reply));
  } else {
    if (waiting_.size() >= capacity_) {
      ++counts_.refused;
      return Refusal{retry_after_locked()};
    }
    job = std::make_shared<Job>();
    job->key = key;
    job->work = std::move(work);
    job->replies.push_back(std::move(reply));
    waiting_.push_back(std::move(job));
    wake_.notify_one();
  }
  ++counts_.pending;
  return std::nullopt;
}

int RenderQueue::retry_after_locked() const {
  // Every waiting job runs before a new one could; the running ones are half done on average.
  const double jobs =
      static_cast<double>(waiting_.size()) + 0.5 * static_cast<double>(running_.size());
  const double per_thread = jobs * seconds_per_job_ / static_cast<double>(threads_.size());
  return std::clamp(static_cast<int>(std::ceil(per_thread)), 1, kMaxRetryAfterS);
}

void RenderQueue::run() {
  std::unique_lock lock(mutex_);
  for (;;) {
    wake_.wait(lock, [this] { return stopping_ || !waiting_.empty(); });
    if (stopping_) return;
    auto job = std::move(waiting_.front());
    waiting_.pop_front();
    running_.push_back(job);
    lock.unlock();

    const auto started = std::chrono::steady_clock::now();
    Response response;
    try {
      response = job->work();
    } catch (...) {
      response = response_for_current_exception("render");
    }
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();

    lock.lock();
    running_.erase(std::find(running_.begin(), running_.end(), job));
    seconds_per_job_ = 0.7 * seconds_per_job_ + 0.3 * seconds;
    // Nobody joins the job any more: its replies can be called without the lock.
    std::vector<Reply> replies = std::move(job->replies);
    counts_.pending -= static_cast<int>(replies.size());
    lock.unlock();
    for (auto& reply : replies) {
      try {
        reply(response);
      } catch (const std::exception& e) {
        daemon::log_error(std::string("api: render reply: ") + e.what());
      }
    }
    lock.lock();
  }
}

RenderCounts RenderQueue::counts() const {
  std::lock_guard lock(mutex_);
  return counts_;
}

void RenderQueue::stop() {
  std::deque<std::shared_ptr<Job>> dropped;
  {
    std::lock_guard lock(mutex_);
    if (stopping_) return;
    stopping_ = true;
    dropped.swap(waiting_);
    for (const auto& job : dropped) counts_.pending -= static_cast<int>(job->replies.size());
  }
  wake_.notify_all();
  for (auto& job : dropped) {
    for (auto& reply : job->replies) reply(shutting_down());
  }
  for (auto& t : threads_) {
    if (t.joinable()) t.join();
  }
}

}  // namespace ptzcov::api
