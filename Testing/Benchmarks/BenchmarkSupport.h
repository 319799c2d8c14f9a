#pragma once

// Wall-clock and memory figures for the benchmark executables.

#include <chrono>
#include <map>
#include <regex>
#include <string>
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

/// The stage times of a command's "Times: ..." line, by stage (repeated stages summed).
// "reading x 0.21 s, checking the tube 0.35 s, ...; total 9.1 s" -> stage -> seconds.
inline std::map<std::string, double> stageTimes(const std::string& out)
{
  std::map<std::string, double> times;
  const auto at = out.find("Times: ");
  if (at == std::string::npos)
  {
    return times;
  }
  const std::string line = out.substr(at + 7, out.find('\n', at) - at - 7);
  const std::regex entry("([^,;]+?) ([0-9.]+) s");
  for (auto it = std::sregex_iterator(line.begin(), line.end(), entry);
       it != std::sregex_iterator(); ++it)
  {
    std::string name = (*it)[1];
    name.erase(0, name.find_first_not_of(' '));
    if (name != "total")
    {
      times[name] += std::stod((*it)[2]);
    }
  }
  return times;
}

inline double sumMatching(const std::map<std::string, double>& times, const std::string& prefix)
{
  double sum = 0.0;
  for (const auto& [name, seconds] : times)
  {
    sum += name.rfind(prefix, 0) == 0 ? seconds : 0.0;
  }
  return sum;
}

} // namespace tubular::benchmark
