#pragma once

#include <Eigen/Core>

#include <algorithm>
#include <cstdint>
#include <vector>

namespace tubular::phantoms
{

// Cubic Catmull-Rom curve through control points, parameterized by s in [0, 1] and resampled
// by arc length so that s is proportional to the distance along the curve.
class SmoothCurve
{
public:
  explicit SmoothCurve(std::vector<Eigen::Vector3d> points) : points_(std::move(points))
  {
    const int samples = 4096;
    table_.resize(samples + 1);
    lengths_.resize(samples + 1);
    double total = 0.0;
    for (int i = 0; i <= samples; ++i)
    {
      table_[i] = raw(static_cast<double>(i) / samples);
      if (i > 0)
      {
        total += (table_[i] - table_[i - 1]).norm();
      }
      lengths_[i] = total;
    }
  }

  double length() const { return lengths_.back(); }

  Eigen::Vector3d operator()(double s) const
  {
    const double target = std::clamp(s, 0.0, 1.0) * lengths_.back();
    const auto it = std::lower_bound(lengths_.begin(), lengths_.end(), target);
    const size_t i =
        std::max<size_t>(1, std::min<size_t>(lengths_.size() - 1, it - lengths_.begin()));
    const double span = lengths_[i] - lengths_[i - 1];
    const double t = span > 0.0 ? (target - lengths_[i - 1]) / span : 0.0;
    const double u0 = static_cast<double>(i - 1) / (table_.size() - 1);
    const double u1 = static_cast<double>(i) / (table_.size() - 1);
    return raw(u0 + t * (u1 - u0));
  }

private:
  Eigen::Vector3d raw(double u) const
  {
    const int segments = static_cast<int>(points_.size()) - 1;
    const double x = std::clamp(u, 0.0, 1.0) * segments;
    const int k = std::min(segments - 1, static_cast<int>(x));
    const double t = x - k;
    const auto p = [&](int i) { return points_[std::clamp(i, 0, segments)]; };
    const Eigen::Vector3d p0 = k == 0 ? 2.0 * p(0) - p(1) : p(k - 1);
    const Eigen::Vector3d p3 = k + 1 == segments ? 2.0 * p(segments) - p(segments - 1) : p(k + 2);
    const Eigen::Vector3d p1 = p(k), p2 = p(k + 1);
    return 0.5 * (2.0 * p1 + (p2 - p0) * t + (2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3) * t * t +
                  (3.0 * p1 - p0 - 3.0 * p2 + p3) * t * t * t);
  }

  std::vector<Eigen::Vector3d> points_;
  std::vector<Eigen::Vector3d> table_;
  std::vector<double> lengths_;
};

/// The centreline of the colon phantoms, `length` mm long, in RAS millimetres around the origin:
/// cecum low on the right, ascending, transverse (sagging), descending and sigmoid colon, rectum.
/// With `wobble` > 0, each control point is moved by up to `wobble` mm in each direction
/// (seeded): the same colon lying otherwise in another scan.
SmoothCurve colonCentreline(double length, double wobble = 0.0, std::uint64_t seed = 0);

} // namespace tubular::phantoms
