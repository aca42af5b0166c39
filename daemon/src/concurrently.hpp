// for_each_concurrently: the loop's way of talking to every camera at once.
#pragma once

#include <cstddef>
#include <future>
#include <vector>

namespace ptzcov::daemon {

// Runs f(i) for every i concurrently and waits for all; each f is bounded by its deadlines.
template <class F>
void for_each_concurrently(std::size_t n, F&& f) {
  std::vector<std::future<void>> tasks;
  tasks.reserve(n);
  for (std::size_t i = 0; i < n; ++i)
    tasks.push_back(std::async(std::launch::async, [&f, i] { f(i); }));
  for (auto& t : tasks) t.get();
}

}  // namespace ptzcov::daemon
