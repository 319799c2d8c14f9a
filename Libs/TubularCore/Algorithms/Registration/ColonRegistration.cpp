#include "Registration/ColonRegistration.h"

#include "Core/Errors.h"
#include "Core/Parallel.h"
#include "Mesh/TriangleTree.h"
#include "Parameterization/Distortion.h"
#include "Shape/Minimizer.h"
#include "Shape/ParameterLocator.h"
#include "Spline/Reparameterization.h"
#include "Unfolding/Centreline.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <complex>
#include <cstdint>
#include <functional>
#include <limits>
#include <numeric>

namespace tubular
{

namespace
{

using Clock = std::chrono::steady_clock;

double seconds(Clock::time_point since)
{
  return std::chrono::duration<double>(Clock::now() - since).count();
}

// Gaussian smoothing of a sequence (sigma in samples), weights renormalized at the ends.
std::vector<double> smoothed(const std::vector<double>& x, double sigma)
{
  const int n = static_cast<int>(x.size());
  const int reach = std::max(1, static_cast<int>(std::ceil(3.0 * sigma)));
  std::vector<double> kernel(2 * reach + 1);
  for (int k = -reach; k <= reach; ++k)
  {
    kernel[k + reach] = std::exp(-0.5 * k * k / (sigma * sigma));
  }
  std::vector<double> out(n, 0.0);
  for (int i = 0; i < n; ++i)
  {
    double sum = 0.0, weight = 0.0;
    for (int k = std::max(-reach, -i); k <= std::min(reach, n - 1 - i); ++k)
    {
      sum += kernel[k + reach] * x[i + k];
      weight += kernel[k + reach];
    }
    out[i] = sum / weight;
  }
  return out;
}

// Blurs an image (rows around, periodic; columns along) with a Gaussian of sigma samples.
Eigen::MatrixXd blurred(const Eigen::MatrixXd& image, double sigma)
{
  if (!(sigma > 0.0))
  {
    return image;
  }
  const int rows = static_cast<int>(image.rows()), cols = static_cast<int>(image.cols());
  const int reach = std::max(1, static_cast<int>(std::ceil(3.0 * sigma)));
  std::vector<double> kernel(2 * reach + 1);
  double total = 0.0;
  for (int k = -reach; k <= reach; ++k)
  {
    total += kernel[k + reach] = std::exp(-0.5 * k * k / (sigma * sigma));
  }
  Eigen::MatrixXd around(rows, cols);
  for (int j = 0; j < cols; ++j)
  {
    for (int i = 0; i < rows; ++i)
    {
      double sum = 0.0;
      for (int k = -reach; k <= reach; ++k)
      {
        sum += kernel[k + reach] * image(((i + k) % rows + rows) % rows, j);
      }
      around(i, j) = sum / total;
    }
  }
  Eigen::MatrixXd out(rows, cols);
  for (int i = 0; i < rows; ++i)
  {
    std::vector<double> row(cols);
    for (int j = 0; j < cols; ++j)
    {
      row[j] = around(i, j);
    }
    const std::vector<double> s = smoothed(row, sigma);
    for (int j = 0; j < cols; ++j)
    {
      out(i, j) = s[j];
    }
  }
  return out;
}

// Shape-preserving cubic interpolation (Fritsch-Carlson): y at x between knots xs (increasing)
// with its derivative, C1 and monotone where the data are. The registration's 1D maps (arc
// length and axial coordinate, the warp, the turn) are sampled every millimetre; linear
// interpolation would put a kink at every sample, and a kink folds a thin face of a mesh mapped
// across it even where the map is one to one.
double knotSlope(const std::vector<double>& xs, const std::vector<double>& ys, size_t i)
{
  const size_t n = xs.size();
  if (n < 2)
  {
    return 0.0;
  }
  if (i == 0 || i + 1 == n)
  {
    const size_t a = i == 0 ? 0 : n - 2;
    const double span = xs[a + 1] - xs[a];
    return span > 0.0 ? (ys[a + 1] - ys[a]) / span : 0.0;
  }
  const double h0 = xs[i] - xs[i - 1], h1 = xs[i + 1] - xs[i];
  if (!(h0 > 0.0) || !(h1 > 0.0))
  {
    return 0.0;
  }
  const double d0 = (ys[i] - ys[i - 1]) / h0, d1 = (ys[i + 1] - ys[i]) / h1;
  if (d0 * d1 <= 0.0)
  {
    return 0.0;
  }
  const double w0 = 2.0 * h1 + h0, w1 = h1 + 2.0 * h0;
  return (w0 + w1) / (w0 / d0 + w1 / d1);
}

// y and dy/dx at x in [xs[i], xs[i + 1]].
double hermite(const std::vector<double>& xs, const std::vector<double>& ys, size_t i, double x,
               double* derivative = nullptr)
{
  const double h = xs[i + 1] - xs[i];
  if (!(h > 0.0))
  {
    if (derivative)
    {
      *derivative = 0.0;
    }
    return ys[i];
  }
  const double t = (x - xs[i]) / h;
  const double m0 = knotSlope(xs, ys, i) * h, m1 = knotSlope(xs, ys, i + 1) * h;
  const double t2 = t * t, t3 = t2 * t;
  const double y0 = ys[i], y1 = ys[i + 1];
  if (derivative)
  {
    *derivative = ((6 * t2 - 6 * t) * y0 + (3 * t2 - 4 * t + 1) * m0 + (-6 * t2 + 6 * t) * y1 +
                   (3 * t2 - 2 * t) * m1) /
                  h;
  }
  return (2 * t3 - 3 * t2 + 1) * y0 + (t3 - 2 * t2 + t) * m0 + (-2 * t3 + 3 * t2) * y1 +
         (t3 - t2) * m1;
}

} // namespace

// One segment of a scan: an open tube with its map, oriented along the colon (its first end the
// one facing the segment before), its angle turned to continue the one before across the gap.
struct ScanPiece
{
  CylindricalMap map;      // the caller's map, turned half a turn in the plane when `flipped`
  bool flipped = false;    // (angle, axial) of the caller's map = (2 pi - angle, h - axial)
  double angleShift = 0.0; // image angle = the (oriented) map's angle + angleShift
  Centreline centreline;
  std::vector<double> arc; // arc length at each centreline sample (mm)
  double length = 0.0;     // of the centreline (mm)
  double start = 0.0;      // where it begins along the scan (mm, the gaps before included)

  double arcOfAxial(double z) const
  {
    const auto& a = centreline.axial;
    if (z <= a.front())
    {
      return 0.0;
    }
    if (z >= a.back())
    {
      return length;
    }
    const size_t i = std::upper_bound(a.begin(), a.end(), z) - a.begin();
    return hermite(a, arc, i - 1, z);
  }
  double axialOfArc(double s) const
  {
    const auto& a = centreline.axial;
    if (s <= 0.0)
    {
      return a.front();
    }
    if (s >= length)
    {
      return a.back();
    }
    const size_t i = std::upper_bound(arc.begin(), arc.end(), s) - arc.begin();
    return hermite(arc, a, i - 1, s);
  }
  // The oriented map's coordinates of the caller's, and back (the same formula).
  Eigen::Vector2d oriented(double angle, double axial) const
  {
    return flipped ? Eigen::Vector2d(wrapAngle(kTwoPi - angle), map.length - axial)
                   : Eigen::Vector2d(angle, axial);
  }
};

// Where a distance along a scan (mm, gaps included) lies: in a segment (its arc length there),
// or in a gap between two, then at the nearer end of the gap.
struct ScanPlace
{
  int piece = 0;
  double arc = 0.0;
  bool inGap = false;
};

// One scan as the registration reads it: its segments in order along the colon, the gaps between
// them (a collapsed stretch, the straight distance between the segments' ends), and its wall as
// images over (angle, mm along the scan) that hold nothing in the gaps.
struct RegistrationScan
{
  std::vector<ScanPiece> pieces;
  double length = 0.0; // along the scan (mm), gaps included
  double meanRadius = 0.0;
  double step = 1.0; // mm between rings of the image
  int around = 0, rings = 0;
  std::vector<char> valid;   // per ring: in a segment (1) or in a gap (0)
  Eigen::MatrixXd radius;    // around x rings: the wall's distance from the centreline (mm)
  std::vector<double> trend; // per ring: the smoothed mean radius (mm)
  Eigen::MatrixXd feature;   // radius / trend - 1, less what changes slowly along; 0 in gaps

  ScanPlace place(double s) const
  {
    for (size_t k = 0; k < pieces.size(); ++k)
    {
      const ScanPiece& p = pieces[k];
      if (s <= p.start + p.length || k + 1 == pieces.size())
      {
        if (s >= p.start || k == 0)
        {
          return {static_cast<int>(k), std::clamp(s - p.start, 0.0, p.length), false};
        }
        // In the gap before segment k: the nearer end.
        const ScanPiece& before = pieces[k - 1];
        const double end = before.start + before.length;
        return s - end < p.start - s ? ScanPlace{static_cast<int>(k) - 1, before.length, true}
                                     : ScanPlace{static_cast<int>(k), 0.0, true};
      }
    }
    return {};
  }
  double arcOf(int piece, double axial) const
  {
    return pieces[static_cast<size_t>(piece)].start +
           pieces[static_cast<size_t>(piece)].arcOfAxial(axial);
  }
  // Wall at `s` mm along the scan: both rings an interpolation there reads hold wall.
  bool ringValid(double s) const
  {
    const double y = s / step;
    const long low = static_cast<long>(std::floor(y)), high = static_cast<long>(std::ceil(y));
    return low >= 0 && high < rings && valid[static_cast<size_t>(low)] &&
           valid[static_cast<size_t>(high)];
  }
};

using Scan = RegistrationScan;

namespace
{

// Gaussian smoothing of the values where `mask` is set, the others left out (weights renormalized).
std::vector<double> maskedSmoothed(const std::vector<double>& x, const std::vector<char>& mask,
                                   double sigma)
{
  std::vector<double> weighted(x.size()), weights(x.size());
  for (size_t i = 0; i < x.size(); ++i)
  {
    weighted[i] = mask[i] ? x[i] : 0.0;
    weights[i] = mask[i] ? 1.0 : 0.0;
  }
  weighted = smoothed(weighted, sigma);
  weights = smoothed(weights, sigma);
  for (size_t i = 0; i < x.size(); ++i)
  {
    weighted[i] = weights[i] > 1e-9 ? weighted[i] / weights[i] : 0.0;
  }
  return weighted;
}

// The segments oriented along the colon and their angles continued across the gaps.
void orientPieces(Scan& scan, const std::vector<ColonSurfacePiece>& input)
{
  std::vector<std::unique_ptr<shape::ParameterLocator>> locators;
  for (size_t k = 0; k < scan.pieces.size(); ++k)
  {
    ScanPiece& p = scan.pieces[k];
    const Eigen::Vector3d first = p.centreline.points.row(0).transpose();
    const Eigen::Vector3d last =
        p.centreline.points.row(p.centreline.points.rows() - 1).transpose();
    bool flip = false;
    if (k > 0)
    {
      const ScanPiece& before = scan.pieces[k - 1];
      const Eigen::Vector3d end =
          before.centreline.points.row(before.centreline.points.rows() - 1).transpose();
      flip = (end - last).norm() < (end - first).norm();
    }
    else if (scan.pieces.size() > 1)
    {
      const ScanPiece& next = scan.pieces[1];
      const auto nearest = [&](const Eigen::Vector3d& x)
      {
        return std::min(
            (x - next.centreline.points.row(0).transpose()).norm(),
            (x - next.centreline.points.row(next.centreline.points.rows() - 1).transpose()).norm());
      };
      flip = nearest(first) < nearest(last);
    }
    if (flip)
    {
      p.flipped = true;
      for (Eigen::Index v = 0; v < p.map.uv.rows(); ++v)
      {
        p.map.uv(v, 0) = wrapAngle(kTwoPi - p.map.uv(v, 0));
        p.map.uv(v, 1) = p.map.length - p.map.uv(v, 1);
      }
      Centreline turned;
      turned.points = p.centreline.points.colwise().reverse();
      for (auto it = p.centreline.axial.rbegin(); it != p.centreline.axial.rend(); ++it)
      {
        turned.axial.push_back(p.map.length - *it);
      }
      p.centreline = std::move(turned);
      std::vector<double> arc(p.arc.size());
      for (size_t i = 0; i < arc.size(); ++i)
      {
        arc[i] = p.length - p.arc[p.arc.size() - 1 - i];
      }
      p.arc = std::move(arc);
    }
    locators.push_back(std::make_unique<shape::ParameterLocator>(*input[k].mesh, p.map));
  }
  // The angle's zero carried across each gap: the direction of angle 0 at the end of a segment,
  // turned with the centreline's tangent to the next segment's start, is the angle the next
  // segment's image takes as its own there.
  const auto frame = [&](size_t k, bool atEnd, Eigen::Vector3d& tangent)
  {
    const ScanPiece& p = scan.pieces[k];
    const Eigen::Index n = p.centreline.points.rows();
    const Eigen::Index i = atEnd ? n - 1 : 0, j = atEnd ? n - 1 - std::min<Eigen::Index>(5, n - 1)
                                                        : std::min<Eigen::Index>(5, n - 1);
    tangent = (atEnd ? p.centreline.points.row(i) - p.centreline.points.row(j)
                     : p.centreline.points.row(j) - p.centreline.points.row(i))
                  .transpose()
                  .normalized();
    const double z = atEnd ? p.centreline.axial.back() : p.centreline.axial.front();
    Eigen::Vector3d d = locators[k]->locate(0.0, z).point - p.centreline.at(z);
    d -= d.dot(tangent) * tangent;
    return Eigen::Vector3d(d.normalized());
  };
  for (size_t k = 1; k < scan.pieces.size(); ++k)
  {
    Eigen::Vector3d t0, t1;
    const Eigen::Vector3d a = frame(k - 1, true, t0);
    const Eigen::Vector3d b = frame(k, false, t1);
    // The smallest rotation taking t0 to t1, applied to a.
    const Eigen::Vector3d axis = t0.cross(t1);
    const double sine = axis.norm(), cosine = t0.dot(t1);
    Eigen::Vector3d moved = a;
    if (sine > 1e-9)
    {
      const Eigen::Vector3d u = axis / sine;
      moved = a * cosine + u.cross(a) * sine + u * u.dot(a) * (1.0 - cosine);
    }
    moved -= moved.dot(t1) * t1;
    // The oriented map's angle runs counter-clockwise about the tangent.
    const double phi = std::atan2(b.cross(moved).dot(t1), b.dot(moved));
    scan.pieces[k].angleShift = scan.pieces[k - 1].angleShift - phi;
  }
}

Scan readScan(const std::vector<ColonSurfacePiece>& input, const ColonRegistrationOptions& options,
              const std::string& which)
{
  if (input.empty())
  {
    throw InvalidInputError("the " + which + " colon has no segments");
  }
  Scan scan;
  double held = 0.0;
  for (size_t k = 0; k < input.size(); ++k)
  {
    const ColonSurfacePiece& piece = input[k];
    if (!piece.mesh || !piece.map || piece.mesh->faceCount() == 0 ||
        piece.map->uv.rows() != piece.mesh->vertexCount() || !(piece.map->length > 0.0))
    {
      throw InvalidInputError("the " + which + " colon" +
                              (input.size() > 1 ? "'s segment " + std::to_string(k + 1) : "") +
                              " needs a mesh with faces and a map of each vertex onto the "
                              "cylinder");
    }
    ScanPiece p;
    p.map = *piece.map;
    p.centreline =
        computeCentreline(*piece.mesh, p.map, std::max(64, static_cast<int>(p.map.length * 20)));
    p.arc.assign(p.centreline.axial.size(), 0.0);
    for (size_t i = 1; i < p.arc.size(); ++i)
    {
      p.arc[i] = p.arc[i - 1] + (p.centreline.points.row(static_cast<Eigen::Index>(i)) -
                                 p.centreline.points.row(static_cast<Eigen::Index>(i - 1)))
                                    .norm();
    }
    p.length = p.arc.back();
    held += p.length;
    scan.pieces.push_back(std::move(p));
  }
  if (!(held >= 100.0))
  {
    throw InvalidInputError("the " + which + " colon is " + std::to_string(held) +
                            " mm long along its centreline: registration needs at least 100 mm "
                            "(folds to align)");
  }
  orientPieces(scan, input);
  scan.step = options.axialStep;
  scan.around = options.around;
  // The gaps: at least three coarse rings (6 mm), so that an alignment can pass through one.
  double position = 0.0;
  for (size_t k = 0; k < scan.pieces.size(); ++k)
  {
    ScanPiece& p = scan.pieces[k];
    if (k > 0)
    {
      const ScanPiece& before = scan.pieces[k - 1];
      const double gap = (before.centreline.points.row(before.centreline.points.rows() - 1) -
                          p.centreline.points.row(0))
                             .norm();
      position += std::max(gap, std::max(6.0, 3.0 * scan.step));
    }
    p.start = position;
    position += p.length;
  }
  scan.length = position;
  scan.rings = static_cast<int>(std::floor(scan.length / scan.step)) + 1;
  if (scan.rings < 16)
  {
    throw InvalidInputError("the " + which + " colon gives " + std::to_string(scan.rings) +
                            " rings at " + std::to_string(scan.step) +
                            " mm apart: choose a smaller step along");
  }
  scan.radius.resize(scan.around, scan.rings);
  scan.valid.assign(scan.rings, 0);
  std::vector<std::unique_ptr<shape::ParameterLocator>> locators;
  for (size_t k = 0; k < scan.pieces.size(); ++k)
  {
    locators.push_back(
        std::make_unique<shape::ParameterLocator>(*input[k].mesh, scan.pieces[k].map));
  }
  parallelFor(scan.rings, 0,
              [&](int j)
              {
                const ScanPlace at = scan.place(j * scan.step);
                if (at.inGap)
                {
                  scan.radius.col(j).setZero();
                  return;
                }
                scan.valid[j] = 1;
                const ScanPiece& p = scan.pieces[static_cast<size_t>(at.piece)];
                const double z = p.axialOfArc(at.arc);
                const Eigen::Vector3d c = p.centreline.at(z);
                for (int i = 0; i < scan.around; ++i)
                {
                  const shape::ParameterHit hit = locators[static_cast<size_t>(at.piece)]->locate(
                      wrapAngle(kTwoPi * i / scan.around - p.angleShift), z);
                  scan.radius(i, j) = (hit.point - c).norm();
                }
              });
  std::vector<double> mean(scan.rings);
  double sum = 0.0;
  int count = 0;
  for (int j = 0; j < scan.rings; ++j)
  {
    mean[j] = scan.radius.col(j).mean();
    if (scan.valid[j])
    {
      sum += mean[j];
      ++count;
    }
  }
  scan.trend = maskedSmoothed(mean, scan.valid, 30.0 / scan.step);
  scan.meanRadius = sum / std::max(1, count);
  // The feature: the radius over the trend, less what changes slowly along the colon. The
  // slow part is the scan's pose, not the wall: where the colon bends, a ring of the map is cut
  // obliquely (an ellipse) and lies off the centreline towards the bend's outside; and the
  // teniae, alike in every third, would leave the turn undecided by thirds of a turn. What
  // remains, the folds (a crescent in one third: the turn's first harmonics tell the thirds
  // apart), the polyps and the teniae's local changes, moves with the wall.
  const double slow = 15.0; // mm
  scan.feature.resize(scan.around, scan.rings);
  for (int i = 0; i < scan.around; ++i)
  {
    std::vector<double> row(scan.rings);
    for (int j = 0; j < scan.rings; ++j)
    {
      row[j] = scan.valid[j] ? scan.radius(i, j) / scan.trend[j] - 1.0 : 0.0;
    }
    const std::vector<double> along = maskedSmoothed(row, scan.valid, slow / scan.step);
    for (int j = 0; j < scan.rings; ++j)
    {
      scan.feature(i, j) = scan.valid[j] ? row[j] - along[j] : 0.0;
    }
  }
  return scan;
}

struct Warp
{
  double cost = std::numeric_limits<double>::infinity();
  std::vector<std::pair<int, int>> path; // (source ring, target ring), increasing
};

// Dynamic time warping of n source rings against m target rings with the cost cost(i, j):
// steps (1,1), (1,2), (2,1) (slopes 1/2 to 2; the two steepest cost `bend` times the median
// cost more, so that the path bends only where the rings ask for it); the path may begin and end
// within `skip` samples of either sequence's ends, each sample left out costing half the median
// cost; only cells within `band` (a fraction of the lengths) of the diagonal are searched.
Warp warp(int n, int m, const std::function<double(int, int)>& costOf, int skipA, int skipB,
          double band, double bend, const std::function<bool(int, int)>& inGap = {})
{
  const auto inBand = [&](int i, int j)
  { return std::abs(static_cast<double>(i) / n - static_cast<double>(j) / m) <= band; };
  std::vector<float> cost(static_cast<size_t>(n) * m, std::numeric_limits<float>::infinity());
  parallelFor(n, 0,
              [&](int i)
              {
                for (int j = 0; j < m; ++j)
                {
                  if (inBand(i, j))
                  {
                    cost[static_cast<size_t>(i) * m + j] = static_cast<float>(costOf(i, j));
                  }
                }
              });
  std::vector<double> sample;
  for (size_t k = 0; k < cost.size(); k += 97)
  {
    if (std::isfinite(cost[k]))
    {
      sample.push_back(cost[k]);
    }
  }
  if (sample.empty())
  {
    return Warp();
  }
  std::nth_element(sample.begin(), sample.begin() + sample.size() / 2, sample.end());
  const double penalty = 0.5 * sample[sample.size() / 2];
  const double bendCost = bend * 2.0 * penalty;
  const auto C = [&](int i, int j) -> double { return cost[static_cast<size_t>(i) * m + j]; };
  std::vector<double> D(static_cast<size_t>(n) * m, std::numeric_limits<double>::infinity());
  std::vector<unsigned char> from(static_cast<size_t>(n) * m, 0);
  const auto at = [&](int i, int j) -> double& { return D[static_cast<size_t>(i) * m + j]; };
  const auto value = [&](int i, int j)
  {
    return i < 0 || j < 0 ? std::numeric_limits<double>::infinity()
                          : D[static_cast<size_t>(i) * m + j];
  };
  for (int i = 0; i < n; ++i)
  {
    for (int j = 0; j < m; ++j)
    {
      const double c = C(i, j);
      if (!std::isfinite(c))
      {
        continue;
      }
      double best = std::numeric_limits<double>::infinity();
      unsigned char step = 0;
      if ((i == 0 && j <= skipB) || (j == 0 && i <= skipA))
      {
        best = penalty * (i + j); // a start
        step = 3;
      }
      const double diagonal = value(i - 1, j - 1);
      if (diagonal < best)
      {
        best = diagonal;
        step = 0;
      }
      // In a gap, steps along one scan alone (see jointWarp).
      if (inGap && inGap(i, j))
      {
        if (value(i - 1, j) < best)
        {
          best = value(i - 1, j);
          step = 4;
        }
        if (value(i, j - 1) < best)
        {
          best = value(i, j - 1);
          step = 5;
        }
      }
      if (j >= 2 && i >= 1)
      {
        const double v = value(i - 1, j - 2) + C(i, j - 1) + bendCost;
        if (v < best)
        {
          best = v;
          step = 1;
        }
      }
      if (i >= 2 && j >= 1)
      {
        const double v = value(i - 2, j - 1) + C(i - 1, j) + bendCost;
        if (v < best)
        {
          best = v;
          step = 2;
        }
      }
      if (std::isfinite(best))
      {
        at(i, j) = best + c;
        from[static_cast<size_t>(i) * m + j] = step;
      }
    }
  }
  Warp result;
  int ei = -1, ej = -1;
  for (int j = std::max(0, m - 1 - skipB); j < m; ++j)
  {
    const double v = value(n - 1, j) + penalty * (m - 1 - j);
    if (v < result.cost)
    {
      result.cost = v;
      ei = n - 1;
      ej = j;
    }
  }
  for (int i = std::max(0, n - 1 - skipA); i < n; ++i)
  {
    const double v = value(i, m - 1) + penalty * (n - 1 - i);
    if (v < result.cost)
    {
      result.cost = v;
      ei = i;
      ej = m - 1;
    }
  }
  if (ei < 0)
  {
    return result;
  }
  int i = ei, j = ej;
  while (true)
  {
    result.path.emplace_back(i, j);
    const unsigned char step = from[static_cast<size_t>(i) * m + j];
    if (step == 3)
    {
      break;
    }
    if (step == 1)
    {
      result.path.emplace_back(i, j - 1);
      i -= 1;
      j -= 2;
    }
    else if (step == 2)
    {
      result.path.emplace_back(i - 1, j);
      i -= 2;
      j -= 1;
    }
    else if (step == 4)
    {
      i -= 1;
    }
    else if (step == 5)
    {
      j -= 1;
    }
    else
    {
      i -= 1;
      j -= 1;
    }
    if (i < 0 || j < 0)
    {
      break;
    }
  }
  std::reverse(result.path.begin(), result.path.end());
  result.cost /= (n + m);
  return result;
}

// The coarse alignment, along and around at once: a dynamic time warping whose states are a
// source ring, a target ring and a turn. Both scans' images are resampled coarsely (rings every
// `ringStep` mm, `bins` angles); a state's cost is the squared difference of the source ring,
// turned, and the target ring; the path takes the steps of `warp` (the two steep ones at a bend
// cost) and may change the turn by one bin per step at `twistCost` times the median cost.
// Deciding the turn with the whole ring at every step, not per window after the rings are
// aligned, keeps the three teniae from leaving thirds of a turn undecided: under a wrong third
// each third's folds would have to move to another third's, and one warp cannot do that for all
// three at once. Ends are free as in `warp`; every turn may start (the roll, the body turned
// over). `reversed`: the target is read from its last ring, its angle the other way.
struct JointWarp
{
  double cost = std::numeric_limits<double>::infinity();
  // The cost without the path's states in gaps (each costs the median): per state, over the
  // median, as `cost` is for a path with no gaps.
  double matchCost = std::numeric_limits<double>::infinity();
  // (source ring, target ring, turn bin) per step, in coarse samples; the turn unwrapped.
  std::vector<std::array<int, 3>> path;
};

JointWarp jointWarp(const Eigen::MatrixXd& source, const Eigen::MatrixXd& target,
                    const std::vector<char>& sourceValid, const std::vector<char>& targetValid,
                    bool reversed, double skip, double band, double bend, double twistCost)
{
  const int bins = static_cast<int>(source.rows());
  const int n = static_cast<int>(source.cols()), m = static_cast<int>(target.cols());
  const int skipA = static_cast<int>(skip * n), skipB = static_cast<int>(skip * m);
  // Band: per source ring, the target rings within `band` of the diagonal.
  std::vector<int> lo(n), hi(n), offset(n + 1, 0);
  for (int i = 0; i < n; ++i)
  {
    const double centre = static_cast<double>(i) / n * m;
    lo[i] = std::max(0, static_cast<int>(std::ceil(centre - band * m)));
    hi[i] = std::min(m - 1, static_cast<int>(std::floor(centre + band * m)));
    offset[i + 1] = offset[i] + std::max(0, hi[i] - lo[i] + 1);
  }
  const size_t states = static_cast<size_t>(offset[n]) * bins;
  std::vector<float> cost(states);
  parallelFor(n, 0,
              [&](int i)
              {
                for (int j = lo[i]; j <= hi[i]; ++j)
                {
                  const Eigen::Index t = reversed ? m - 1 - j : j;
                  float* c = &cost[(static_cast<size_t>(offset[i]) + (j - lo[i])) * bins];
                  for (int q = 0; q < bins; ++q)
                  {
                    double sum = 0.0;
                    for (int k = 0; k < bins; ++k)
                    {
                      const int a = reversed ? ((q - k) % bins + bins) % bins : (k + q) % bins;
                      const double r = source(k, i) - target(a, t);
                      sum += r * r;
                    }
                    c[q] = static_cast<float>(sum);
                  }
                }
              });
  const auto index = [&](int i, int j, int q) -> size_t
  { return (static_cast<size_t>(offset[i]) + (j - lo[i])) * bins + q; };
  const auto inside = [&](int i, int j) { return i >= 0 && j >= lo[i] && j <= hi[i]; };
  // A state where either ring lies in a gap (a collapsed stretch) costs the median: it neither
  // helps nor hurts, so the alignment passes through the gap at whatever slope the wall on either
  // side asks for.
  const auto holds = [&](int i, int j)
  {
    return sourceValid[static_cast<size_t>(i)] &&
           targetValid[static_cast<size_t>(reversed ? m - 1 - j : j)];
  };
  std::vector<double> sample;
  for (int i = 0; i < n; i += 3)
  {
    for (int j = lo[i]; j <= hi[i]; j += 7)
    {
      if (holds(i, j))
      {
        sample.push_back(
            cost[(static_cast<size_t>(offset[i]) + (j - lo[i])) * bins + (i + j) % bins]);
      }
    }
  }
  if (sample.empty())
  {
    return JointWarp();
  }
  std::nth_element(sample.begin(), sample.begin() + sample.size() / 2, sample.end());
  const double median = std::max(1e-30, sample[sample.size() / 2]);
  for (int i = 0; i < n; ++i)
  {
    for (int j = lo[i]; j <= hi[i]; ++j)
    {
      if (!holds(i, j))
      {
        std::fill_n(cost.begin() + static_cast<std::ptrdiff_t>(
                                       (static_cast<size_t>(offset[i]) + (j - lo[i])) * bins),
                    bins, static_cast<float>(median));
      }
    }
  }
  const double penalty = 0.5 * median, bendCost = bend * median, turnCost = twistCost * median;
  constexpr double infinity = std::numeric_limits<double>::infinity();
  std::vector<double> D(states, infinity);
  // Per state: the step (0 diagonal, 1 two along the target, 2 two along the source, 3 a start)
  // and the turn it came from, as step * 256 + turn. Within a gap (either ring in a collapsed
  // stretch) the turn may change freely: the segments on either side were parameterized apart,
  // and the wall that would tell how they turn against each other is not there.
  std::vector<std::uint16_t> from(states, 0);
  std::vector<int> changes;
  for (int i = 0; i < n; ++i)
  {
    for (int j = lo[i]; j <= hi[i]; ++j)
    {
      const bool free = !holds(i, j);
      changes.clear();
      if (free)
      {
        for (int c = -(bins / 2); c < bins - bins / 2; ++c)
        {
          changes.push_back(c);
        }
      }
      else
      {
        changes = {-1, 0, 1};
      }
      for (int q = 0; q < bins; ++q)
      {
        const size_t here = index(i, j, q);
        double best = infinity;
        std::uint16_t how = 0;
        if ((i == 0 && j <= skipB) || (j == 0 && i <= skipA))
        {
          best = penalty * (i + j);
          how = static_cast<std::uint16_t>(3 * 256 + q);
        }
        if (free)
        {
          // In a gap the collapsed stretch may be any length against the wall the other scan
          // holds there (the gap is laid out as the straight distance between the segments'
          // ends, shorter than the colon was): steps along one scan alone, at no bend cost.
          for (int p = 0; p < bins; ++p)
          {
            if (inside(i - 1, j))
            {
              const double v = D[index(i - 1, j, p)];
              if (v < best)
              {
                best = v;
                how = static_cast<std::uint16_t>(4 * 256 + p);
              }
            }
            if (j >= 1 && inside(i, j - 1))
            {
              const double v = D[index(i, j - 1, p)];
              if (v < best)
              {
                best = v;
                how = static_cast<std::uint16_t>(5 * 256 + p);
              }
            }
          }
        }
        for (const int change : changes)
        {
          const int p = ((q - change) % bins + bins) % bins;
          const double extra = change != 0 && !free ? turnCost : 0.0;
          if (inside(i - 1, j - 1))
          {
            const double v = D[index(i - 1, j - 1, p)] + extra;
            if (v < best)
            {
              best = v;
              how = static_cast<std::uint16_t>(0 * 256 + p);
            }
          }
          if (j >= 2 && inside(i - 1, j - 2) && inside(i, j - 1))
          {
            const double v =
                D[index(i - 1, j - 2, p)] + cost[index(i, j - 1, p)] + bendCost + extra;
            if (v < best)
            {
              best = v;
              how = static_cast<std::uint16_t>(1 * 256 + p);
            }
          }
          if (i >= 2 && inside(i - 2, j - 1) && inside(i - 1, j))
          {
            const double v =
                D[index(i - 2, j - 1, p)] + cost[index(i - 1, j, p)] + bendCost + extra;
            if (v < best)
            {
              best = v;
              how = static_cast<std::uint16_t>(2 * 256 + p);
            }
          }
        }
        if (std::isfinite(best))
        {
          D[here] = best + cost[here];
          from[here] = how;
        }
      }
    }
  }
  JointWarp result;
  int ei = -1, ej = -1, eq = -1;
  const auto consider = [&](int i, int j, double left)
  {
    if (!inside(i, j))
    {
      return;
    }
    for (int q = 0; q < bins; ++q)
    {
      const double v = D[index(i, j, q)] + left;
      if (v < result.cost)
      {
        result.cost = v;
        ei = i;
        ej = j;
        eq = q;
      }
    }
  };
  for (int j = std::max(0, m - 1 - skipB); j < m; ++j)
  {
    consider(n - 1, j, penalty * (m - 1 - j));
  }
  for (int i = std::max(0, n - 1 - skipA); i < n; ++i)
  {
    consider(i, m - 1, penalty * (n - 1 - i));
  }
  if (ei < 0)
  {
    return result;
  }
  int i = ei, j = ej, q = eq, turn = eq;
  while (i >= 0 && j >= 0)
  {
    result.path.push_back({i, j, turn});
    const std::uint16_t how = from[index(i, j, q)];
    const int step = how / 256, p = how % 256;
    if (step == 3)
    {
      break;
    }
    turn -= static_cast<int>(std::lround(std::remainder(q - p, bins)));
    q = p;
    if (step == 1)
    {
      result.path.push_back({i, j - 1, turn});
      i -= 1;
      j -= 2;
    }
    else if (step == 2)
    {
      result.path.push_back({i - 1, j, turn});
      i -= 2;
      j -= 1;
    }
    else if (step == 4)
    {
      i -= 1;
    }
    else if (step == 5)
    {
      j -= 1;
    }
    else
    {
      i -= 1;
      j -= 1;
    }
  }
  std::reverse(result.path.begin(), result.path.end());
  result.cost /= (n + m) * median;
  int gaps = 0;
  for (const auto& [pi, pj, pq] : result.path)
  {
    gaps += holds(pi, pj) ? 0 : 1;
  }
  result.matchCost = (result.cost * (n + m) - gaps) / std::max(1, n + m - gaps);
  return result;
}

// Bilinear sample of an image (rows periodic in the angle; columns along, clamped) at
// (angle, arc length) with its gradient (per radian, per mm).
struct ImageSample
{
  double value = 0.0, dAngle = 0.0, dArc = 0.0;
};
ImageSample sampleImage(const Eigen::MatrixXd& image, double step, double angle, double arc)
{
  const int rows = static_cast<int>(image.rows()), cols = static_cast<int>(image.cols());
  const double x = wrapAngle(angle) / kTwoPi * rows;
  const double y = std::clamp(arc / step, 0.0, cols - 1.0);
  const int i0 = std::min(rows - 1, static_cast<int>(x)),
            j0 = std::min(cols - 2, static_cast<int>(y));
  const int i1 = (i0 + 1) % rows, j1 = j0 + 1;
  const double fx = x - i0, fy = y - j0;
  const double a = image(i0, j0), b = image(i1, j0), c = image(i0, j1), d = image(i1, j1);
  ImageSample s;
  s.value = (1 - fx) * (1 - fy) * a + fx * (1 - fy) * b + (1 - fx) * fy * c + fx * fy * d;
  s.dAngle = ((1 - fy) * (b - a) + fy * (d - c)) * rows / kTwoPi;
  s.dArc = ((1 - fx) * (c - a) + fx * (d - b)) / step;
  return s;
}

} // namespace

struct ColonRegistration::Data
{
  Scan source, target;
  double sign = 1.0; // the target's angle runs with the source's (+1) or against it (-1)
  // The coarse map per source ring: target arc length w (mm) and turn phi (radians).
  std::vector<double> warp, turn;
  // Where the source's rings have a counterpart on the target.
  int firstInside = 0, lastInside = 0;
  // The refinement: a reparameterization of the source cylinder (angle, arc / meanRadius).
  std::unique_ptr<spline::ReparameterizationGrid> grid;
  spline::Displacement displacement;

  // The source arc length of each sample of warp and turn (mm).
  std::vector<double> knots;
  // The coarse map at source arc length s (mm): target arc, turn and their derivatives.
  void coarse(double s, double& w, double& phi, double& dw, double& dphi) const
  {
    const double step = source.step;
    const int n = static_cast<int>(warp.size());
    const double y = std::clamp(s / step, 0.0, n - 1.0);
    const int j = std::min(n - 2, static_cast<int>(y));
    w = hermite(knots, warp, j, y * step, &dw);
    phi = hermite(knots, turn, j, y * step, &dphi);
    // Beyond the ends, continue the first or last slope.
    if (s < 0.0)
    {
      w += dw * s;
      phi += dphi * s;
    }
    else if (s > (n - 1) * step)
    {
      w += dw * (s - (n - 1) * step);
      phi += dphi * (s - (n - 1) * step);
    }
  }
  // Source (angle, arc) -> target (angle, arc), refined when the grid is set.
  Eigen::Vector2d apply(double angle, double arc) const
  {
    double a = angle, s = arc;
    if (grid)
    {
      const spline::MappedPoint p = grid->map(displacement, angle, arc / source.meanRadius);
      a = p.value(0);
      s = p.value(1) * source.meanRadius;
    }
    double w, phi, dw, dphi;
    coarse(s, w, phi, dw, dphi);
    return Eigen::Vector2d(sign * a + phi, w);
  }
};

ColonRegistration::ColonRegistration() = default;
ColonRegistration::~ColonRegistration() = default;
ColonRegistration::ColonRegistration(ColonRegistration&&) noexcept = default;
ColonRegistration& ColonRegistration::operator=(ColonRegistration&&) noexcept = default;

double ColonRegistration::sourceLength() const
{
  return data_ ? data_->source.length : 0.0;
}
double ColonRegistration::targetLength() const
{
  return data_ ? data_->target.length : 0.0;
}
const Eigen::MatrixXd& ColonRegistration::sourceWall() const
{
  static const Eigen::MatrixXd none;
  return data_ ? data_->source.feature : none;
}

const Eigen::MatrixXd& ColonRegistration::targetWall() const
{
  static const Eigen::MatrixXd none;
  return data_ ? data_->target.feature : none;
}

double ColonRegistration::wallStep() const
{
  return data_ ? data_->source.step : 1.0;
}

double ColonRegistration::sourceArcLength(double axial, int piece) const
{
  if (!data_ || piece < 0 || piece >= static_cast<int>(data_->source.pieces.size()))
  {
    return 0.0;
  }
  const ScanPiece& p = data_->source.pieces[static_cast<size_t>(piece)];
  return data_->source.arcOf(piece, p.oriented(0.0, axial)(1));
}

double ColonRegistration::targetArcLengthOf(double axial, int piece) const
{
  if (!data_ || piece < 0 || piece >= static_cast<int>(data_->target.pieces.size()))
  {
    return 0.0;
  }
  const ScanPiece& p = data_->target.pieces[static_cast<size_t>(piece)];
  return data_->target.arcOf(piece, p.oriented(0.0, axial)(1));
}

namespace
{

Eigen::Vector2d imagePosition(const Scan& scan, int piece, double angle, double axial)
{
  if (piece < 0 || piece >= static_cast<int>(scan.pieces.size()))
  {
    return Eigen::Vector2d::Zero();
  }
  const ScanPiece& p = scan.pieces[static_cast<size_t>(piece)];
  const Eigen::Vector2d u = p.oriented(angle, axial);
  return Eigen::Vector2d(wrapAngle(u(0) + p.angleShift), scan.arcOf(piece, u(1)));
}

} // namespace

Eigen::Vector2d ColonRegistration::sourceImagePosition(int piece, double angle, double axial) const
{
  return data_ ? imagePosition(data_->source, piece, angle, axial) : Eigen::Vector2d::Zero();
}

Eigen::Vector2d ColonRegistration::targetImagePosition(int piece, double angle, double axial) const
{
  return data_ ? imagePosition(data_->target, piece, angle, axial) : Eigen::Vector2d::Zero();
}

Eigen::Vector2d ColonRegistration::mapImage(double angle, double arc) const
{
  if (!data_)
  {
    return Eigen::Vector2d::Zero();
  }
  const Eigen::Vector2d t = data_->apply(angle, arc);
  return Eigen::Vector2d(wrapAngle(t(0)), t(1));
}

bool ColonRegistration::sourceHolds(double arc) const
{
  return data_ && data_->source.ringValid(arc);
}

bool ColonRegistration::targetHolds(double arc) const
{
  return data_ && data_->target.ringValid(arc);
}

ColonMappedPoint ColonRegistration::mapPoint(int piece, double angle, double axial) const
{
  ColonMappedPoint result;
  if (!data_ || piece < 0 || piece >= static_cast<int>(data_->source.pieces.size()))
  {
    return result;
  }
  const Data& d = *data_;
  const ScanPiece& from = d.source.pieces[static_cast<size_t>(piece)];
  const Eigen::Vector2d u = from.oriented(angle, axial);
  const double s = d.source.arcOf(piece, u(1));
  const Eigen::Vector2d t = d.apply(u(0) + from.angleShift, s);
  const ScanPlace at = d.target.place(t(1));
  const ScanPiece& to = d.target.pieces[static_cast<size_t>(at.piece)];
  const double ring = s / d.source.step;
  result.piece = at.piece;
  result.inGap = at.inGap;
  result.inside = !at.inGap && ring >= d.firstInside - 0.5 && ring <= d.lastInside + 0.5 &&
                  t(1) >= 0.0 && t(1) <= d.target.length;
  const double oriented = wrapAngle(t(0) - to.angleShift);
  result.coordinates = to.oriented(oriented, to.axialOfArc(at.arc));
  return result;
}

Eigen::Vector2d ColonRegistration::map(double angle, double axial, bool* inside) const
{
  const ColonMappedPoint p = mapPoint(0, angle, axial);
  if (inside)
  {
    *inside = p.inside;
  }
  return p.coordinates;
}

ColonRegistration registerColons(const TriangleMesh& sourceMesh, const CylindricalMap& sourceMap,
                                 const TriangleMesh& targetMesh, const CylindricalMap& targetMap,
                                 const ColonRegistrationOptions& options)
{
  return registerColons(std::vector<ColonSurfacePiece>{{&sourceMesh, &sourceMap}},
                        std::vector<ColonSurfacePiece>{{&targetMesh, &targetMap}}, options);
}

ColonRegistration registerColons(const std::vector<ColonSurfacePiece>& source,
                                 const std::vector<ColonSurfacePiece>& target,
                                 const ColonRegistrationOptions& options)
{
  if (options.around < 24 || !(options.axialStep > 0.0) || options.levels < 0 ||
      !(options.smoothness >= 0.0))
  {
    throw InvalidInputError("the registration needs at least 24 samples around, a positive step "
                            "along, 0 or more levels and a smoothness of 0 or more");
  }
  const auto report = [&](double fraction, const std::string& stage)
  {
    if (options.progress)
    {
      options.progress(fraction, stage);
    }
  };
  ColonRegistration result;
  result.data_ = std::make_unique<ColonRegistration::Data>();
  ColonRegistration::Data& d = *result.data_;
  auto start = Clock::now();
  report(0.0, "reading the walls");
  d.source = readScan(source, options, "source");
  report(0.1, "reading the walls");
  d.target = readScan(target, options, "target");
  result.statistics_.features = seconds(start);

  const double variance = std::max(1e-12, d.source.feature.squaredNorm() / d.source.feature.size());

  // 1. Along and around at once, coarsely: the joint warp of rings and turn, both directions.
  start = Clock::now();
  report(0.2, "aligning the folds and teniae");
  const int n = d.source.rings, m = d.target.rings;
  d.knots.resize(n);
  for (int i = 0; i < n; ++i)
  {
    d.knots[i] = i * d.source.step;
  }
  const int skipA = n / 10, skipB = m / 10;
  const double band = 0.25, bend = 0.5;
  const double ringStep = std::max(2.0, d.source.step);
  const int bins = 48;
  const auto coarseImage = [&](const Scan& scan)
  {
    const Eigen::MatrixXd image = blurred(scan.feature, 3.0 / scan.step);
    const int rings = static_cast<int>(std::floor(scan.length / ringStep)) + 1;
    Eigen::MatrixXd coarse(bins, rings);
    for (int j = 0; j < rings; ++j)
    {
      for (int k = 0; k < bins; ++k)
      {
        coarse(k, j) = sampleImage(image, scan.step, kTwoPi * k / bins, j * ringStep).value;
      }
    }
    return coarse;
  };
  const Eigen::MatrixXd coarseSource = coarseImage(d.source), coarseTarget = coarseImage(d.target);
  const auto coarseValid = [&](const Scan& scan, Eigen::Index rings)
  {
    std::vector<char> valid(static_cast<size_t>(rings));
    for (Eigen::Index j = 0; j < rings; ++j)
    {
      valid[static_cast<size_t>(j)] = scan.ringValid(j * ringStep) ? 1 : 0;
    }
    return valid;
  };
  const std::vector<char> sourceValid = coarseValid(d.source, coarseSource.cols());
  const std::vector<char> targetValid = coarseValid(d.target, coarseTarget.cols());
  const double twistCost = 2.0;
  const JointWarp forward = jointWarp(coarseSource, coarseTarget, sourceValid, targetValid, false,
                                      0.1, band, bend, twistCost);
  const JointWarp backward = jointWarp(coarseSource, coarseTarget, sourceValid, targetValid, true,
                                       0.1, band, bend, twistCost);
  const bool reversed = backward.cost < forward.cost;
  // The contrast on the wall both scans hold (the gaps' neutral cost would dilute it).
  const JointWarp& chosenWarp = reversed ? backward : forward;
  const JointWarp& otherWarp = reversed ? forward : backward;
  result.contrast_ = otherWarp.matchCost / std::max(1e-12, chosenWarp.matchCost) - 1.0;
  const JointWarp& joint = reversed ? backward : forward;
  if (joint.path.empty())
  {
    throw SolverError("the two colons could not be aligned along their length");
  }
  d.sign = reversed ? -1.0 : 1.0;
  result.reversed_ = reversed;
  // A path -> the target arc length per source ring (the mean where the path runs along the
  // target), continued beyond its ends at the path's mean slope, smoothed, kept monotone.
  const auto setWarp = [&](const Warp& chosen)
  {
    if (chosen.path.empty())
    {
      throw SolverError("the two colons could not be aligned along their length");
    }
    std::vector<double> sum(n, 0.0), count(n, 0.0);
    for (const auto& [i, j] : chosen.path)
    {
      sum[i] += j;
      count[i] += 1.0;
    }
    d.firstInside = chosen.path.front().first;
    d.lastInside = chosen.path.back().first;
    const double slope = d.lastInside > d.firstInside
                             ? (chosen.path.back().second - chosen.path.front().second) /
                                   static_cast<double>(d.lastInside - d.firstInside)
                             : 1.0;
    std::vector<double> ring(n, 0.0);
    int previous = d.firstInside;
    ring[previous] = sum[previous] / count[previous];
    for (int i = d.firstInside + 1; i <= d.lastInside; ++i)
    {
      if (count[i] > 0.0)
      {
        ring[i] = sum[i] / count[i];
        for (int k = previous + 1; k < i; ++k)
        {
          ring[k] = ring[previous] + (ring[i] - ring[previous]) * (k - previous) / (i - previous);
        }
        previous = i;
      }
    }
    for (int i = 0; i < d.firstInside; ++i)
    {
      ring[i] = ring[d.firstInside] - slope * (d.firstInside - i);
    }
    for (int i = d.lastInside + 1; i < n; ++i)
    {
      ring[i] = ring[d.lastInside] + slope * (i - d.lastInside);
    }
    ring = smoothed(ring, 4.0 / d.source.step);
    for (int i = 1; i < n; ++i)
    {
      ring[i] = std::max(ring[i], ring[i - 1] + 0.25);
    }
    d.warp.resize(n);
    for (int i = 0; i < n; ++i)
    {
      d.warp[i] = (reversed ? (m - 1) - ring[i] : ring[i]) * d.target.step;
    }
  };
  // Per source ring, the segments it joins (the source's, the target's there; 0 in a gap): the
  // turn may jump where this changes (segments parameterized apart), and is smooth within a run.
  const auto links = [&]()
  {
    std::vector<int> id(static_cast<size_t>(n));
    for (int i = 0; i < n; ++i)
    {
      const int a =
          d.source.valid[static_cast<size_t>(i)] ? d.source.place(i * d.source.step).piece + 1 : 0;
      const int b = d.target.ringValid(d.warp[i]) ? d.target.place(d.warp[i]).piece + 1 : 0;
      id[static_cast<size_t>(i)] = a * 1024 + b;
    }
    return id;
  };
  const auto runSmoothed =
      [](const std::vector<double>& x, const std::vector<int>& id, double sigma)
  {
    std::vector<double> out = x;
    for (size_t a = 0; a < x.size();)
    {
      size_t b = a;
      while (b + 1 < x.size() && id[b + 1] == id[a])
      {
        ++b;
      }
      const std::vector<double> run(x.begin() + static_cast<std::ptrdiff_t>(a),
                                    x.begin() + static_cast<std::ptrdiff_t>(b + 1));
      const std::vector<double> smooth = smoothed(run, sigma);
      std::copy(smooth.begin(), smooth.end(), out.begin() + static_cast<std::ptrdiff_t>(a));
      a = b + 1;
    }
    return out;
  };
  {
    // The joint path in the fine rings; its turn per source ring, unwrapped and smoothed.
    const double f = ringStep / d.source.step, g = ringStep / d.target.step;
    const int coarseM = static_cast<int>(coarseTarget.cols());
    Warp fine;
    std::vector<double> turnSum(n, 0.0), turnCount(n, 0.0);
    for (const auto& [i, j, q] : joint.path)
    {
      const int si = std::min(n - 1, static_cast<int>(std::lround(i * f)));
      const double target = (reversed ? coarseM - 1 - j : j) * g;
      const int tj =
          std::clamp(static_cast<int>(std::lround(reversed ? (m - 1) - target : target)), 0, m - 1);
      fine.path.emplace_back(si, tj);
      turnSum[si] += q * kTwoPi / bins;
      turnCount[si] += 1.0;
    }
    setWarp(fine);
    d.turn.assign(n, 0.0);
    int previous = -1;
    for (int i = 0; i < n; ++i)
    {
      if (turnCount[i] > 0.0)
      {
        d.turn[i] = turnSum[i] / turnCount[i];
        if (previous < 0)
        {
          std::fill(d.turn.begin(), d.turn.begin() + i, d.turn[i]);
        }
        for (int k = previous + 1; previous >= 0 && k < i; ++k)
        {
          d.turn[k] =
              d.turn[previous] + (d.turn[i] - d.turn[previous]) * (k - previous) / (i - previous);
        }
        previous = i;
      }
    }
    std::fill(d.turn.begin() + previous + 1, d.turn.end(), d.turn[previous]);
    d.turn = runSmoothed(d.turn, links(), 10.0 / d.source.step);
  }
  result.statistics_.axial = seconds(start);

  // 2. Around it: a turn per window from the images' circular cross-correlation, chosen by a
  // dynamic programme that lets it change slowly.
  start = Clock::now();
  report(0.35, "aligning the teniae around the colon");
  const int around = d.source.around;
  // Each window's turn within a sixteenth of a turn of the current one (the joint warp's): this
  // step makes the turn exact, the joint warp has decided it.
  const auto setTurns = [&](double turnBlur)
  {
    const std::vector<double> guide = d.turn;
    // The target's image at each source ring's counterpart.
    Eigen::MatrixXd warped(around, n);
    for (int i = 0; i < n; ++i)
    {
      const double y = std::clamp(d.warp[i] / d.target.step, 0.0, m - 1.0);
      const int j = std::min(m - 2, static_cast<int>(y));
      const double f = y - j;
      warped.col(i) = (1 - f) * d.target.feature.col(j) + f * d.target.feature.col(j + 1);
    }
    // Compared blurred along (the folds' alignment is not yet exact; unblurred, a fold missed by
    // its own width would count as missing and the thirds could not be told apart).
    const Eigen::MatrixXd sourceBlurred = blurred(d.source.feature, turnBlur / d.source.step);
    warped = blurred(warped, turnBlur / d.source.step);
    const int window = std::max(8, static_cast<int>(std::round(40.0 / d.source.step)));
    const int stride = window / 2;
    std::vector<int> centres;
    for (int c = d.firstInside + window / 2; c <= d.lastInside - window / 2; c += stride)
    {
      centres.push_back(c);
    }
    if (centres.empty())
    {
      centres.push_back((d.firstInside + d.lastInside) / 2);
    }
    const int windows = static_cast<int>(centres.size());
    Eigen::MatrixXd score(windows, around);
    parallelFor(windows, 0,
                [&](int k)
                {
                  const int from = std::max(0, centres[k] - window / 2);
                  const int to = std::min(n - 1, centres[k] + window / 2);
                  double ss = 0.0, tt = 0.0;
                  for (int j = from; j <= to; ++j)
                  {
                    ss += sourceBlurred.col(j).squaredNorm();
                    tt += warped.col(j).squaredNorm();
                  }
                  const double norm = std::sqrt(std::max(ss * tt, 1e-300));
                  for (int q = 0; q < around; ++q)
                  {
                    double st = 0.0;
                    for (int j = from; j <= to; ++j)
                    {
                      for (int i = 0; i < around; ++i)
                      {
                        const int t =
                            reversed ? ((q - i) % around + around) % around : (i + q) % around;
                        st += sourceBlurred(i, j) * warped(t, j);
                      }
                    }
                    score(k, q) = st / norm;
                  }
                });
    // Each window's turn as a correction of the guide's, within a sixteenth of a turn; a dynamic
    // programme over windows lets the correction change by at most 3 samples between
    // neighbours, and freely where the windows join other segments (the guide jumps there).
    const int reach = std::max(1, around / 16), width = 2 * reach + 1;
    const std::vector<int> id = links();
    std::vector<long> base(windows);
    Eigen::MatrixXd relative(windows, width);
    for (int k = 0; k < windows; ++k)
    {
      base[k] = std::lround(guide[centres[k]] / kTwoPi * around);
      for (int r = 0; r < width; ++r)
      {
        const long q = ((base[k] + r - reach) % around + around) % around;
        relative(k, r) = score(k, static_cast<Eigen::Index>(q));
      }
    }
    const int maxStep = 3;
    const double stepCost = 0.01;
    Eigen::MatrixXd best(windows, width);
    Eigen::MatrixXi back(windows, width);
    best.row(0) = relative.row(0);
    for (int k = 1; k < windows; ++k)
    {
      const bool jump =
          id[static_cast<size_t>(centres[k])] != id[static_cast<size_t>(centres[k - 1])];
      for (int r = 0; r < width; ++r)
      {
        double top = -std::numeric_limits<double>::infinity();
        int arg = r;
        for (int p = 0; p < width; ++p)
        {
          const int delta = r - p;
          if (!jump && std::abs(delta) > maxStep)
          {
            continue;
          }
          const double v = best(k - 1, p) - (jump ? 0.0 : stepCost * delta * delta);
          if (v > top)
          {
            top = v;
            arg = p;
          }
        }
        best(k, r) = top + relative(k, r);
        back(k, r) = arg;
      }
    }
    std::vector<int> chosen(windows);
    best.row(windows - 1).maxCoeff(&chosen[windows - 1]);
    for (int k = windows - 1; k > 0; --k)
    {
      chosen[k - 1] = back(k, chosen[k]);
    }
    // The corrections, with a parabolic sub-sample peak.
    std::vector<double> corrections(windows);
    std::vector<int> shift(windows);
    for (int k = 0; k < windows; ++k)
    {
      const int q = static_cast<int>(((base[k] + chosen[k] - reach) % around + around) % around);
      shift[k] = q;
      const double l = score(k, (q + around - 1) % around), c = score(k, q),
                   r = score(k, (q + 1) % around);
      const double denominator = l - 2.0 * c + r;
      const double offset =
          denominator < 0.0 ? std::clamp(0.5 * (l - r) / denominator, -0.5, 0.5) : 0.0;
      const double turn = (q + offset) * kTwoPi / around;
      corrections[k] = std::remainder(turn - guide[centres[k]], kTwoPi);
    }
    std::vector<double> correction(static_cast<size_t>(n));
    for (int i = 0; i < n; ++i)
    {
      if (i <= centres.front())
      {
        correction[i] = corrections.front();
      }
      else if (i >= centres.back())
      {
        correction[i] = corrections.back();
      }
      else
      {
        const int k = static_cast<int>(std::upper_bound(centres.begin(), centres.end(), i) -
                                       centres.begin()) -
                      1;
        const double f = static_cast<double>(i - centres[k]) / (centres[k + 1] - centres[k]);
        correction[i] = (1 - f) * corrections[k] + f * corrections[k + 1];
      }
    }
    correction = runSmoothed(correction, id, 0.5 * window);
    d.turn.resize(n);
    for (int i = 0; i < n; ++i)
    {
      d.turn[i] = guide[i] + correction[i];
    }
    double total = 0.0;
    for (int k = 0; k < windows; ++k)
    {
      total += score(k, shift[k]);
    }
    return total / windows;
  };
  setTurns(4.0);
  const auto measure = [&](double& correlation, double& residual)
  {
    double sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0, sr = 0;
    long count = 0;
    for (int j = d.firstInside; j <= d.lastInside; ++j)
    {
      for (int i = 0; i < around; ++i)
      {
        if (!d.source.valid[static_cast<size_t>(j)])
        {
          break;
        }
        const Eigen::Vector2d t = d.apply(kTwoPi * i / around, j * d.source.step);
        if (t(1) < 0.0 || t(1) > d.target.length || !d.target.ringValid(t(1)))
        {
          continue;
        }
        const double x = d.source.feature(i, j);
        const double y = sampleImage(d.target.feature, d.target.step, t(0), t(1)).value;
        const double rx = d.source.radius(i, j);
        const double ry = sampleImage(d.target.radius, d.target.step, t(0), t(1)).value;
        sx += x;
        sy += y;
        sxx += x * x;
        syy += y * y;
        sxy += x * y;
        // The radii compared at one distension: the target's scaled to the source's trend.
        const double ty = std::clamp(t(1) / d.target.step, 0.0, m - 1.0);
        const double trend = d.target.trend[static_cast<size_t>(std::lround(ty))];
        sr += std::abs(rx - ry * d.source.trend[j] / trend);
        ++count;
      }
    }
    if (count < 2)
    {
      correlation = 0.0;
      residual = 0.0;
      return;
    }
    const double cx = sxx - sx * sx / count, cy = syy - sy * sy / count;
    const double cxy = sxy - sx * sy / count;
    correlation = cxy / std::sqrt(std::max(cx * cy, 1e-300));
    residual = sr / count;
  };
  // The turn known, the rings are compared whole at the full resolution and the turn made exact
  // again.
  {
    std::vector<Eigen::VectorXd> turned(n);
    for (int i = 0; i < n; ++i)
    {
      // The source ring in the target's angles: target angle sign * theta + turn.
      turned[i].resize(around);
      for (int t = 0; t < around; ++t)
      {
        const double theta = d.sign * (kTwoPi * t / around - d.turn[i]);
        turned[i](t) = sampleImage(d.source.feature, d.source.step, theta, i * d.source.step).value;
      }
    }
    const double scale = 1.0 / (around * variance);
    const Warp whole = warp(
        n, m,
        [&](int i, int j)
        {
          const Eigen::Index t = reversed ? m - 1 - j : j;
          if (!d.source.valid[static_cast<size_t>(i)] || !d.target.valid[static_cast<size_t>(t)])
          {
            return 1.0; // a gap: about the median of the scaled costs
          }
          return scale * (turned[i] - d.target.feature.col(t)).squaredNorm();
        },
        skipA, skipB, band, bend,
        [&](int i, int j)
        {
          const Eigen::Index t = reversed ? m - 1 - j : j;
          return !d.source.valid[static_cast<size_t>(i)] || !d.target.valid[static_cast<size_t>(t)];
        });
    setWarp(whole);
    setTurns(2.0);
  }
  for (int i = 0; i < n; ++i)
  {
    if (!std::isfinite(d.warp[i]) || !std::isfinite(d.turn[i]))
    {
      throw SolverError("the two colons could not be aligned (no finite alignment at " +
                        std::to_string(i * d.source.step) + " mm along the source)");
    }
  }
  result.axialOffset_ = d.warp[0];
  {
    const auto [low, high] = std::minmax_element(d.turn.begin(), d.turn.end());
    result.twistRange_ = *high - *low;
    const double mean = std::accumulate(d.turn.begin(), d.turn.end(), 0.0) / n;
    result.angularOffset_ = std::remainder(mean, kTwoPi);
  }
  result.statistics_.angular = seconds(start);

  // The correlation and residual of the images under the current map, over the wall both hold.
  double residual = 0.0;
  measure(result.coarseCorrelation_, residual);

  // 3. Refinement: a B-spline reparameterization of the source cylinder before the coarse map.
  start = Clock::now();
  const double h = d.source.length / d.source.meanRadius;
  Eigen::VectorXd parameters;
  std::unique_ptr<spline::ReparameterizationGrid> grid;
  for (int level = 1; level <= options.levels; ++level)
  {
    report(0.5 + 0.45 * (level - 1) / options.levels, "refining (level " + std::to_string(level) +
                                                          " of " + std::to_string(options.levels) +
                                                          ")");
    if (!grid)
    {
      grid = std::make_unique<spline::ReparameterizationGrid>(
          spline::ReparameterizationGrid::forLevel(1, h));
      parameters = Eigen::VectorXd::Zero(grid->parameterCount());
    }
    else
    {
      parameters = grid->refine(parameters);
      grid = std::make_unique<spline::ReparameterizationGrid>(grid->refined());
    }
    // Images blurred to the level's scale; samples every `sampleStride` pixels.
    const double blur = 2.0 * std::pow(2.0, options.levels - level);
    const Eigen::MatrixXd sourceImage = blurred(d.source.feature, std::max(0.5, blur / 2.0));
    const Eigen::MatrixXd targetImage = blurred(d.target.feature, std::max(0.5, blur / 2.0));
    const int sampleStride = level < options.levels ? 3 : 2;
    std::vector<std::array<int, 2>> samples;
    for (int j = d.firstInside; j <= d.lastInside; j += sampleStride)
    {
      for (int i = (j / sampleStride) % sampleStride;
           d.source.valid[static_cast<size_t>(j)] && i < around; i += sampleStride)
      {
        samples.push_back({i, j});
      }
    }
    const double norm = 1.0 / (static_cast<double>(samples.size()) * variance);
    const spline::ReparameterizationGrid& g = *grid;
    const double R = d.source.meanRadius;
    shape::Objective objective = [&](const Eigen::VectorXd& x, Eigen::VectorXd& gradient)
    {
      const spline::Displacement disp = g.expand(x);
      Eigen::VectorXd dirichlet;
      const double smooth = g.dirichletEnergy(x, &dirichlet);
      gradient = options.smoothness * dirichlet;
      double energy = options.smoothness * smooth;
      for (const auto& [i, j] : samples)
      {
        const double angle = kTwoPi * i / around, t = j * d.source.step / R;
        const spline::MappedPoint p = g.map(disp, angle, t);
        const double s = p.value(1) * R;
        double w, phi, dw, dphi;
        d.coarse(s, w, phi, dw, dphi);
        if (w < 0.0 || w > d.target.length || !d.target.ringValid(w))
        {
          continue;
        }
        const ImageSample f = sampleImage(targetImage, d.target.step, d.sign * p.value(0) + phi, w);
        const double r = f.value - sourceImage(i, j);
        energy += norm * r * r;
        const Eigen::Vector2d de(2.0 * norm * r * f.dAngle * d.sign,
                                 2.0 * norm * r * (f.dAngle * dphi + f.dArc * dw) * R);
        g.addParameterGradient(angle, t, de, gradient);
      }
      result.statistics_.refinementEvaluations++;
      return energy;
    };
    shape::MinimizerSettings settings;
    settings.maxIterations = 60;
    settings.gradientTolerance = 1e-7;
    settings.relativeDecrease = 1e-5;
    const Eigen::VectorXd before = parameters;
    shape::minimize(objective, parameters, settings);
    // The fold check: a level that folds the map is pulled back towards the previous one.
    for (int attempt = 0; attempt < 8; ++attempt)
    {
      const double det =
          g.minimumJacobianDeterminant(g.expand(parameters), 4 * g.around(), 4 * g.along());
      if (det > 0.05)
      {
        break;
      }
      parameters = 0.5 * (parameters + before);
    }
  }
  if (grid)
  {
    d.displacement = grid->expand(parameters);
    result.minimumJacobian_ =
        grid->minimumJacobianDeterminant(d.displacement, 4 * grid->around(), 4 * grid->along());
    d.grid = std::move(grid);
  }
  result.statistics_.refinement = seconds(start);
  measure(result.correlation_, result.meanResidual_);
  result.poorMatch_ = result.correlation_ < options.poorMatchCorrelation ||
                      result.contrast_ < options.poorMatchContrast;
  report(1.0, "done");
  return result;
}

struct MapPointLocator::Tree
{
  TriangleTree tree;
  Tree(const TriangleMesh& mesh) : tree(mesh.V, mesh.F) {}
};

MapPointLocator::MapPointLocator(const TriangleMesh& mesh, const CylindricalMap& map)
    : tree_(std::make_unique<Tree>(mesh)), mesh_(mesh), map_(map)
{
}
MapPointLocator::~MapPointLocator() = default;

Eigen::Vector2d MapPointLocator::locate(const Eigen::Vector3d& point, double* distance) const
{
  const TriangleTree::ClosestPoint closest = tree_->tree.closestPoint(point);
  if (distance)
  {
    *distance = closest.distance;
  }
  const auto angles = unwrappedFaceAngles(mesh_.F, map_.uv, closest.face);
  double angle = 0.0, axial = 0.0;
  for (int k = 0; k < 3; ++k)
  {
    angle += closest.barycentric(k) * angles[k];
    axial += closest.barycentric(k) * map_.uv(mesh_.F(closest.face, k), 1);
  }
  return Eigen::Vector2d(wrapAngle(angle), axial);
}

} // namespace tubular
