#pragma once

// Wall-clock and memory figures for the benchmark executables.

#include <chrono>
#include <sys/resource.h>

namespace tubular::benchmark
{

class Stopwatch
{
public:
  Stopwatch() : start_(std::chrono::steady_clock::now()) {}
  double seconds() const
  {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

private:
  std::chrono::steady_clock::time_point start_;
};

/// Peak resident memory of this process so far, in GB.
inline double peakMemoryGB()
{
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / (1024.0 * 1024.0);
}

} // namespace tubular::benchmark
