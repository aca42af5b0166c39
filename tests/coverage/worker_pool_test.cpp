// The engine's fork-join pool: every task exactly once per job, jobs back to back (caught by
// threads still spinning from the last one) or after a pause (by threads asleep), exceptions
// carried to the caller, and a pool destroyed while its threads spin or sleep.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>
#include <vector>

#include "worker_pool.hpp"

namespace ptzcov {
namespace {

using namespace std::chrono_literals;

// Runs a job of `count` tasks and checks that each ran once, on a valid slot.
void expect_each_task_once(coverage::WorkerPool& pool, std::size_t count) {
  std::vector<std::atomic<int>> runs(count);
  std::atomic<int> bad_slot{0};
  pool.run(count, [&](std::size_t i, int slot) {
    runs[i].fetch_add(1);
    if (slot < 0 || slot >= pool.threads()) bad_slot.fetch_add(1);
  });
  for (std::size_t i = 0; i < count; ++i) ASSERT_EQ(runs[i].load(), 1) << "task " << i;
  EXPECT_EQ(bad_slot.load(), 0);
}

TEST(WorkerPool, EveryTaskOnceWhetherTheThreadsSpinOrSleep) {
  for (int threads : {1, 2, 4}) {
    coverage::WorkerPool pool(threads);
    ASSERT_EQ(pool.threads(), threads);
    for (std::size_t job = 0; job < 200; ++job) expect_each_task_once(pool, 1 + job % 70);
    for (int job = 0; job < 5; ++job) {
      std::this_thread::sleep_for(5ms);  // well past the spin: the workers are asleep
      expect_each_task_once(pool, 64);
    }
  }
}

TEST(WorkerPool, BothThreadsTakePartInALongJob) {
  coverage::WorkerPool pool(2);
  std::atomic<int> on_worker{0};
  pool.run(16, [&](std::size_t, int slot) {
    std::this_thread::sleep_for(2ms);
    if (slot == 1) on_worker.fetch_add(1);
  });
  EXPECT_GT(on_worker.load(), 0);
}

TEST(WorkerPool, ATasksExceptionReachesTheCallerAndThePoolGoesOn) {
  coverage::WorkerPool pool(2);
  std::atomic<int> ran{0};
  EXPECT_THROW(pool.run(32,
                        [&](std::size_t i, int) {
                          ran.fetch_add(1);
                          if (i == 7) throw std::runtime_error("task 7");
                        }),
               std::runtime_error);
  EXPECT_EQ(ran.load(), 32);  // the others still ran
  expect_each_task_once(pool, 40);
}

TEST(WorkerPool, DestroyedWhileItsThreadsSpinOrSleep) {
  for (auto pause : {0ms, 5ms}) {
    coverage::WorkerPool pool(3);
    expect_each_task_once(pool, 10);
    std::this_thread::sleep_for(pause);
  }  // each destructor must return (a hang fails the test by its timeout)
}

}  // namespace
}  // namespace ptzcov
