#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace tubular
{

/// A small deterministic generator (SplitMix64). Unlike the standard distributions, its
/// output is the same on every platform and library, so phantoms are reproducible anywhere.
class Random
{
public:
  explicit Random(std::uint64_t seed) : state_(seed) {}

  std::uint64_t next()
  {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }

  /// Uniform in [0, 1).
  double uniform() { return static_cast<double>(next() >> 11) * (1.0 / 9007199254740992.0); }

  /// Uniform in [low, high).
  double uniform(double low, double high) { return low + (high - low) * uniform(); }

  /// A standard normal deviate (Box-Muller on two uniforms).
  double gaussian()
  {
    const double u = std::max(uniform(), 1e-300), v = uniform();
    return std::sqrt(-2.0 * std::log(u)) * std::cos(2.0 * M_PI * v);
  }

private:
  std::uint64_t state_;
};

} // namespace tubular
