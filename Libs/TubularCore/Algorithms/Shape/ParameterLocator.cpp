#include "Shape/ParameterLocator.h"

#include "Core/Errors.h"
#include "Parameterization/Distortion.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace tubular::shape
{

namespace
{

// Barycentric coordinates of p in the planar triangle (a, b, c); false when degenerate.
bool planarBarycentric(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                       const Eigen::Vector2d& c, Eigen::Vector3d& out)
{
  const Eigen::Vector2d e1 = b - a, e2 = c - a, d = p - a;
  const double det = e1.x() * e2.y() - e1.y() * e2.x();
  if (!(std::abs(det) > 0.0))
  {
    return false;
  }
  const double s = (d.x() * e2.y() - d.y() * e2.x()) / det;
  const double t = (e1.x() * d.y() - e1.y() * d.x()) / det;
  out = Eigen::Vector3d(1.0 - s - t, s, t);
  return true;
}

} // namespace

ParameterLocator::ParameterLocator(const TriangleMesh& mesh, const CylindricalMap& map)
    : mesh_(mesh), map_(map)
{
  const int faces = mesh.faceCount();
  const double h = map.length;
  if (faces == 0 || map.uv.rows() != mesh.vertexCount() || !(h > 0.0))
  {
    throw InvalidInputError("sampling a parameterization needs a mesh with faces and a map of "
                            "each vertex");
  }
  const double cells = std::max(1.0, faces / 2.0);
  around_ = std::max(1, static_cast<int>(std::lround(std::sqrt(cells * kTwoPi / h))));
  along_ = std::max(1, static_cast<int>(std::lround(cells / around_)));
  cellAngle_ = kTwoPi / around_;
  cellAxial_ = h / along_;
  faceAngles_.resize(faces);
  std::vector<std::array<int, 4>> ranges(faces);
  std::vector<int> counts(static_cast<size_t>(around_) * along_ + 1, 0);
  for (int f = 0; f < faces; ++f)
  {
    const auto a = unwrappedFaceAngles(mesh.F, map.uv, f);
    faceAngles_[f] = Eigen::Vector3d(a[0], a[1], a[2]);
    const double lo = std::min({a[0], a[1], a[2]}), hi = std::max({a[0], a[1], a[2]});
    double zlo = std::numeric_limits<double>::infinity(), zhi = -zlo;
    for (int k = 0; k < 3; ++k)
    {
      zlo = std::min(zlo, map.uv(mesh.F(f, k), 1));
      zhi = std::max(zhi, map.uv(mesh.F(f, k), 1));
    }
    const int i0 = static_cast<int>(std::floor(lo / cellAngle_));
    const int i1 = std::min(i0 + around_ - 1, static_cast<int>(std::floor(hi / cellAngle_)));
    const int j0 = std::clamp(static_cast<int>(std::floor(zlo / cellAxial_)), 0, along_ - 1);
    const int j1 = std::clamp(static_cast<int>(std::floor(zhi / cellAxial_)), 0, along_ - 1);
    ranges[f] = {i0, i1, j0, j1};
    for (int j = j0; j <= j1; ++j)
    {
      for (int i = i0; i <= i1; ++i)
      {
        ++counts[bucketOf(((i % around_) + around_) % around_, j) + 1];
      }
    }
  }
  start_.assign(counts.size(), 0);
  for (size_t b = 1; b < counts.size(); ++b)
  {
    start_[b] = start_[b - 1] + counts[b];
  }
  faces_.resize(start_.back());
  std::vector<int> fill(start_.begin(), start_.end() - 1);
  for (int f = 0; f < faces; ++f)
  {
    const auto& r = ranges[f];
    for (int j = r[2]; j <= r[3]; ++j)
    {
      for (int i = r[0]; i <= r[1]; ++i)
      {
        faces_[fill[bucketOf(((i % around_) + around_) % around_, j)]++] = f;
      }
    }
  }
}

ParameterHit ParameterLocator::locate(double angle, double axial) const
{
  const double h = map_.length;
  angle = wrapAngle(angle);
  axial = std::clamp(axial, 0.0, h);
  const int bi = std::min(around_ - 1, static_cast<int>(angle / cellAngle_));
  const int bj = std::clamp(static_cast<int>(axial / cellAxial_), 0, along_ - 1);
  ParameterHit best;
  double bestOutside = std::numeric_limits<double>::infinity();
  // The bucket first; its neighbours only when numerical error left the point outside.
  for (int ring = 0; ring <= 1 && bestOutside > 0.0; ++ring)
  {
    for (int dj = -ring; dj <= ring; ++dj)
    {
      for (int di = -ring; di <= ring; ++di)
      {
        if (ring == 1 && std::abs(di) != 1 && std::abs(dj) != 1)
        {
          continue;
        }
        const int j = bj + dj;
        if (j < 0 || j >= along_)
        {
          continue;
        }
        const int b = bucketOf(((bi + di) % around_ + around_) % around_, j);
        for (int k = start_[b]; k < start_[b + 1]; ++k)
        {
          const int f = faces_[k];
          const Eigen::Vector3d& a = faceAngles_[f];
          // The copy of the query angle on the face's branch.
          const double shifted = angle + kTwoPi * std::round((a[0] - angle) / kTwoPi);
          Eigen::Vector3d bary;
          if (!planarBarycentric(Eigen::Vector2d(shifted, axial),
                                 Eigen::Vector2d(a[0], map_.uv(mesh_.F(f, 0), 1)),
                                 Eigen::Vector2d(a[1], map_.uv(mesh_.F(f, 1), 1)),
                                 Eigen::Vector2d(a[2], map_.uv(mesh_.F(f, 2), 1)), bary))
          {
            continue;
          }
          const double outside = std::max(0.0, -bary.minCoeff());
          if (outside < bestOutside)
          {
            bestOutside = outside;
            best.face = f;
            best.barycentric = bary;
            if (outside == 0.0)
            {
              break;
            }
          }
        }
      }
    }
  }
  if (best.face < 0)
  {
    throw SolverError("no face of the map holds the parameter (" + std::to_string(angle) + ", " +
                      std::to_string(axial) + ")");
  }
  if (bestOutside > 0.0)
  {
    best.barycentric = best.barycentric.cwiseMax(0.0);
    best.barycentric /= best.barycentric.sum();
  }
  for (int k = 0; k < 3; ++k)
  {
    best.point += best.barycentric(k) * mesh_.V.row(mesh_.F(best.face, k)).transpose();
  }
  return best;
}

Eigen::Matrix<double, Eigen::Dynamic, 3>
ParameterLocator::sample(const Eigen::Matrix<double, Eigen::Dynamic, 2>& parameters) const
{
  Eigen::Matrix<double, Eigen::Dynamic, 3> points(parameters.rows(), 3);
  for (Eigen::Index k = 0; k < parameters.rows(); ++k)
  {
    points.row(k) = locate(parameters(k, 0), parameters(k, 1)).point.transpose();
  }
  return points;
}

} // namespace tubular::shape
