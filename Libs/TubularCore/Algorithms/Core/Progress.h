#pragma once

#include <functional>
#include <string>

namespace tubular
{

/// Receives the fraction of the work done, in [0, 1] and never decreasing, and a short
/// description of the current stage. An empty function means "nobody is listening".
using ProgressCallback = std::function<void(double fraction, const std::string& stage)>;

/// Maps the progress of one step onto a sub-range [begin, end] of the caller's progress.
class ProgressRange
{
public:
  ProgressRange(ProgressCallback callback, double begin, double end)
      : callback_(std::move(callback)), begin_(begin), end_(end)
  {
  }

  /// Reports `fraction` (in [0, 1]) of this range.
  void report(double fraction, const std::string& stage) const
  {
    if (callback_)
    {
      const double clamped = fraction < 0.0 ? 0.0 : (fraction > 1.0 ? 1.0 : fraction);
      callback_(begin_ + clamped * (end_ - begin_), stage);
    }
  }

  /// A callback for a nested step that covers [begin, end] of this range.
  ProgressCallback subrange(double begin, double end) const
  {
    if (!callback_)
    {
      return {};
    }
    const ProgressRange nested(callback_, begin_ + begin * (end_ - begin_),
                               begin_ + end * (end_ - begin_));
    return [nested](double fraction, const std::string& stage) { nested.report(fraction, stage); };
  }

private:
  ProgressCallback callback_;
  double begin_;
  double end_;
};

} // namespace tubular
