// A pool of threads over independent work items, private to src/roughride/:
// the one way the library spreads work over cores (sweep cases, the parts
// of a profile analysis). Each item writes its own slot, so results do not
// depend on the thread count or on the order items finish.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <thread>
#include <vector>

namespace roughride::detail {

// Workers for `count` items with `jobs` requested (0: the machine's hardware threads).
inline std::size_t worker_count(std::size_t count, int jobs) {
  const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
  return std::min<std::size_t>(count, jobs > 0 ? std::size_t(jobs) : hw);
}

// Calls work(i) once for each i < count on `workers` threads, the caller's
// among them. Returns each item's exception (null where it succeeded).
template <class Work>
std::vector<std::exception_ptr> parallel_for(std::size_t count, std::size_t workers, const Work& work) {
  std::vector<std::exception_ptr> errors(count);
  std::atomic<std::size_t> next{0};
  const auto run = [&] {
    for (std::size_t i; (i = next.fetch_add(1)) < count;) {
      try {
        work(i);
      } catch (...) {
        errors[i] = std::current_exception();
      }
    }
  };
  {
    std::vector<std::jthread> pool;
    for (std::size_t w = 1; w < workers; ++w) pool.emplace_back(run);
    run();
  }  // the jthreads join here
  return errors;
}

}  // namespace roughride::detail
