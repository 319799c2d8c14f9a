#include "Unfolding/FlatNavigation.h"

#include "Core/Errors.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

namespace tubular
{

Eigen::Vector2d FlatImageLayout::parameterOfPixel(int x, int y) const
{
  const double fromLeft = x + 0.5, fromBottom = height - (y + 0.5);
  return {(fromLeft - left) / pixelsPerUnit, (fromBottom - bottom) / pixelsPerUnit};
}

Eigen::Vector2i FlatImageLayout::pixelOfParameter(double angle, double axial) const
{
  const double fromLeft = left + angle * pixelsPerUnit;
  const double fromBottom = bottom + axial * pixelsPerUnit;
  return {static_cast<int>(std::floor(fromLeft)),
          static_cast<int>(std::floor(height - fromBottom))};
}

FlatImageLayout layoutFlatImage(double length, int width, int height)
{
  if (width < 0 || height < 0 || (width == 0 && height == 0) || !(length > 0.0))
  {
    throw InvalidInputError("a flat view needs a positive width or height (got " +
                            std::to_string(width) + " x " + std::to_string(height) + ")");
  }
  FlatImageLayout layout;
  layout.length = length;
  if (height == 0)
  {
    height = std::max(1, static_cast<int>(std::lround(width * length / kTwoPi)));
  }
  if (width == 0)
  {
    width = std::max(1, static_cast<int>(std::lround(height * kTwoPi / length)));
  }
  layout.width = width;
  layout.height = height;
  layout.pixelsPerUnit = std::min(width / kTwoPi, height / length);
  layout.left = 0.5 * (width - kTwoPi * layout.pixelsPerUnit);
  layout.bottom = 0.5 * (height - length * layout.pixelsPerUnit);
  return layout;
}

FlatNavigator::FlatNavigator(const FlatMesh& flat, const Centreline& centreline,
                             const Eigen::MatrixX3d& surfaceNormals)
    : flat_(flat), centreline_(centreline), normals_(surfaceNormals),
      surfaceTree_(flat.surface, flat.plane.F)
{
  const int m = flat.plane.faceCount();
  // About two faces per cell, with square-ish cells.
  const double cellsWanted = std::max(1.0, m / 2.0);
  columns_ = std::max(1, static_cast<int>(std::sqrt(cellsWanted * kTwoPi / flat.length)));
  rows_ = std::max(1, static_cast<int>(cellsWanted / columns_));
  cells_.assign(static_cast<size_t>(columns_) * rows_, {});
  for (int f = 0; f < m; ++f)
  {
    double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300};
    for (int k = 0; k < 3; ++k)
    {
      for (int d = 0; d < 2; ++d)
      {
        lo[d] = std::min(lo[d], flat.plane.V(flat.plane.F(f, k), d));
        hi[d] = std::max(hi[d], flat.plane.V(flat.plane.F(f, k), d));
      }
    }
    const int c0 = std::clamp(static_cast<int>(lo[0] / kTwoPi * columns_), 0, columns_ - 1);
    const int c1 = std::clamp(static_cast<int>(hi[0] / kTwoPi * columns_), 0, columns_ - 1);
    const int r0 = std::clamp(static_cast<int>(lo[1] / flat.length * rows_), 0, rows_ - 1);
    const int r1 = std::clamp(static_cast<int>(hi[1] / flat.length * rows_), 0, rows_ - 1);
    for (int r = r0; r <= r1; ++r)
    {
      for (int c = c0; c <= c1; ++c)
      {
        cells_[static_cast<size_t>(r) * columns_ + c].push_back(f);
      }
    }
  }
}

FlatNavigator::~FlatNavigator() = default;

std::optional<SurfaceHit> FlatNavigator::hitAtParameter(const Eigen::Vector2d& parameter) const
{
  const double angle = parameter.x(), axial = parameter.y();
  const double tolerance = 1e-9 * std::max(kTwoPi, flat_.length);
  if (angle < -tolerance || angle > kTwoPi + tolerance || axial < -tolerance ||
      axial > flat_.length + tolerance)
  {
    return std::nullopt;
  }
  const int c = std::clamp(static_cast<int>(angle / kTwoPi * columns_), 0, columns_ - 1);
  const int r = std::clamp(static_cast<int>(axial / flat_.length * rows_), 0, rows_ - 1);
  // The containing face, or the one whose barycentric coordinates fail least (on edges).
  double bestScore = -1e300;
  SurfaceHit best;
  for (int f : cells_[static_cast<size_t>(r) * columns_ + c])
  {
    const Eigen::Vector2d a = flat_.plane.V.row(flat_.plane.F(f, 0)).head<2>().transpose();
    const Eigen::Vector2d b = flat_.plane.V.row(flat_.plane.F(f, 1)).head<2>().transpose();
    const Eigen::Vector2d d = flat_.plane.V.row(flat_.plane.F(f, 2)).head<2>().transpose();
    const double area = (b - a).x() * (d - a).y() - (b - a).y() * (d - a).x();
    if (area == 0.0)
    {
      continue;
    }
    const auto cross = [](const Eigen::Vector2d& u, const Eigen::Vector2d& v)
    { return u.x() * v.y() - u.y() * v.x(); };
    const Eigen::Vector2d p(angle, axial);
    Eigen::Vector3d w(cross(b - p, d - p) / area, cross(d - p, a - p) / area, 0.0);
    w[2] = 1.0 - w[0] - w[1];
    const double score = w.minCoeff();
    if (score > bestScore)
    {
      bestScore = score;
      best.flatFace = f;
      best.barycentric = w;
    }
  }
  if (best.flatFace < 0)
  {
    return std::nullopt;
  }
  best.parameter = parameter;
  best.point.setZero();
  best.outwardNormal.setZero();
  for (int k = 0; k < 3; ++k)
  {
    const int v = flat_.plane.F(best.flatFace, k);
    best.point += best.barycentric[k] * flat_.surface.row(v).transpose();
    best.outwardNormal += best.barycentric[k] * normals_.row(v).transpose();
  }
  best.outwardNormal.normalize();
  return best;
}

Eigen::Vector2d FlatNavigator::parameterOfPoint(const Eigen::Vector3d& point) const
{
  const TriangleTree::ClosestPoint nearest = surfaceTree_.closestPoint(point);
  Eigen::Vector2d parameter = Eigen::Vector2d::Zero();
  for (int k = 0; k < 3; ++k)
  {
    parameter += nearest.barycentric[k] *
                 flat_.plane.V.row(flat_.plane.F(nearest.face, k)).head<2>().transpose();
  }
  return parameter;
}

bool FlatNavigator::sees(const Eigen::Vector3d& eye, const Eigen::Vector3d& target) const
{
  // Stop just short of the target so its own faces do not count.
  const Eigen::Vector3d towards = target - eye;
  const double distance = towards.norm();
  if (distance == 0.0)
  {
    return true;
  }
  const Eigen::Vector3d end =
      target - towards * std::min(0.5, 1e-4 * std::max(1.0, distance) / distance);
  return !surfaceTree_.segmentHits(eye, end);
}

CameraPose FlatNavigator::cameraFor(const SurfaceHit& hit) const
{
  CameraPose pose;
  pose.focalPoint = hit.point;
  const Eigen::Vector3d centre = centreline_.at(hit.parameter.y());
  pose.position = centre;
  if (!sees(centre, hit.point))
  {
    pose.fallback = true;
    const double radius = std::max((hit.point - centre).norm(), 1e-6);
    double distance = radius;
    for (int attempt = 0; attempt < 12; ++attempt, distance *= 0.5)
    {
      pose.position = hit.point - distance * hit.outwardNormal;
      if (sees(pose.position, hit.point))
      {
        break;
      }
    }
  }
  Eigen::Vector3d view = pose.focalPoint - pose.position;
  if (view.norm() > 0.0)
  {
    view.normalize();
  }
  Eigen::Vector3d up = centreline_.tangent(hit.parameter.y());
  up -= up.dot(view) * view;
  if (up.norm() < 1e-6)
  {
    up = view.unitOrthogonal();
  }
  pose.viewUp = up.normalized();
  return pose;
}

} // namespace tubular
