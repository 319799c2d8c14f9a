#pragma once
// Matching polyp candidates to a detection phantom's polyps, for the tests and the benchmark.

#include "Detection/PolypDetection.h"
#include "Phantoms/PolypPhantoms.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace tubular::testing
{

struct PolypMatch
{
  /// Per polyp of the phantom: the candidate that found it, or -1.
  std::vector<int> candidateOf;
  /// Per candidate: whether it found a polyp (of any size).
  std::vector<char> used;
  int reportable = 0, found = 0, falseCandidates = 0;
  double worstSizeError = 0.0; // mm, over the polyps found of `minimum` mm or more
};

/// A polyp is found when a candidate lies within max(5 mm, size / 2 + 2 mm) of its top (the
/// nearest such); polyps of `minimum` mm or more are the reportable ones; a candidate that found
/// no polyp is false (one on a smaller polyp is neither).
inline PolypMatch matchPolyps(const phantoms::DetectionColonPhantom& phantom,
                              const PolypDetection& detection, double minimum = 6.0)
{
  PolypMatch m;
  m.used.assign(detection.candidates.size(), 0);
  for (const phantoms::SessilePolyp& polyp : phantom.polyps)
  {
    const double reach = std::max(5.0, 0.5 * polyp.size + 2.0);
    int best = -1;
    for (size_t c = 0; c < detection.candidates.size(); ++c)
    {
      const double d = (detection.candidates[c].top - polyp.top).norm();
      if (d < reach && (best < 0 || d < (detection.candidates[best].top - polyp.top).norm()))
      {
        best = static_cast<int>(c);
      }
    }
    m.candidateOf.push_back(best);
    if (best >= 0)
    {
      m.used[best] = 1;
    }
    if (polyp.size >= minimum)
    {
      ++m.reportable;
      if (best >= 0)
      {
        ++m.found;
        m.worstSizeError =
            std::max(m.worstSizeError, std::abs(detection.candidates[best].size - polyp.size));
      }
    }
  }
  m.falseCandidates = static_cast<int>(std::count(m.used.begin(), m.used.end(), 0));
  return m;
}

} // namespace tubular::testing
