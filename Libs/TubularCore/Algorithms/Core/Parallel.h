#pragma once

// A parallel loop over independent items on a few threads. Each item's work must not depend on
// which thread runs it, so results are the same whatever the thread count.

#include <algorithm>
#include <atomic>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace tubular
{

/// The thread count for `requested` (0: the machine's cores), at most `items`.
inline int threadCount(int requested, int items)
{
  int n = requested > 0 ? requested : static_cast<int>(std::thread::hardware_concurrency());
  return std::max(1, std::min(n, items));
}

/// Calls fn(i) for i = 0 .. count - 1 on `threads` threads (0: all cores). The first exception
/// thrown by an item is rethrown after every thread has stopped taking items.
inline void parallelFor(int count, int threads, const std::function<void(int)>& fn)
{
  const int n = threadCount(threads, count);
  if (n <= 1)
  {
    for (int i = 0; i < count; ++i)
    {
      fn(i);
    }
    return;
  }
  std::atomic<int> next{0};
  std::atomic<bool> failed{false};
  std::exception_ptr error;
  std::mutex errorMutex;
  const auto work = [&]()
  {
    for (int i = next++; i < count && !failed; i = next++)
    {
      try
      {
        fn(i);
      }
      catch (...)
      {
        std::lock_guard<std::mutex> lock(errorMutex);
        if (!error)
        {
          error = std::current_exception();
        }
        failed = true;
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < n; ++t)
  {
    pool.emplace_back(work);
  }
  work();
  for (auto& thread : pool)
  {
    thread.join();
  }
  if (error)
  {
    std::rethrow_exception(error);
  }
}

} // namespace tubular
