#include "Unfolding/FlatNavigation.h"

#include "Core/Errors.h"
#include "Core/Parallel.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

namespace tubular
{

Eigen::Vector2d FlatImageLayout::parameterOfPixel(int x, int y) const
{
  const double fromLeft = x + 0.5, fromBottom = height - (y + 0.5);
  return origin +
         Eigen::Vector2d((fromLeft - left) / pixelsPerUnit, (fromBottom - bottom) / pixelsPerUnit);
}

Eigen::Vector2i FlatImageLayout::pixelOfParameter(double x, double y) const
{
  const double fromLeft = left + (x - origin.x()) * pixelsPerUnit;
  const double fromBottom = bottom + (y - origin.y()) * pixelsPerUnit;
  return {static_cast<int>(std::floor(fromLeft)),
          static_cast<int>(std::floor(height - fromBottom))};
}

FlatImageLayout layoutFlatImage(double length, int width, int height)
{
  return layoutFlatImage({Eigen::Vector2d::Zero(), Eigen::Vector2d(kTwoPi, length)}, width, height);
}

FlatImageLayout layoutFlatImage(const std::array<Eigen::Vector2d, 2>& extent, int width, int height)
{
  const Eigen::Vector2d size = extent[1] - extent[0];
  if (width < 0 || height < 0 || (width == 0 && height == 0) || !(size.x() > 0.0) ||
      !(size.y() > 0.0))
  {
    throw InvalidInputError("a flat view needs a positive width or height (got " +
                            std::to_string(width) + " x " + std::to_string(height) + ")");
  }
  FlatImageLayout layout;
  layout.length = size.y();
  layout.origin = extent[0];
  layout.size = size;
  if (height == 0)
  {
    height = std::max(1, static_cast<int>(std::lround(width * size.y() / size.x())));
  }
  if (width == 0)
  {
    width = std::max(1, static_cast<int>(std::lround(height * size.x() / size.y())));
  }
  layout.width = width;
  layout.height = height;
  layout.pixelsPerUnit = std::min(width / size.x(), height / size.y());
  layout.left = 0.5 * (width - size.x() * layout.pixelsPerUnit);
  layout.bottom = 0.5 * (height - size.y() * layout.pixelsPerUnit);
  return layout;
}

FlatNavigator::FlatNavigator(const FlatMesh& flat, const Centreline& centreline,
                             const Eigen::MatrixX3d& surfaceNormals)
    : FlatNavigator(flat, std::vector<Centreline>{centreline}, surfaceNormals)
{
}

FlatNavigator::FlatNavigator(const FlatMesh& flat, std::vector<Centreline> centrelines,
                             const Eigen::MatrixX3d& surfaceNormals)
    : flat_(flat), centrelines_(std::move(centrelines)), normals_(surfaceNormals),
      surfaceTree_(flat.surface, flat.plane.F)
{
  const size_t wanted = std::max<size_t>(1, flat.strips.size());
  if (centrelines_.size() != wanted)
  {
    throw InvalidInputError("the flat view has " + std::to_string(wanted) + " strip(s) but " +
                            std::to_string(centrelines_.size()) + " centreline(s)");
  }
  const auto box = flat.extent();
  origin_ = box[0];
  size_ = (box[1] - box[0]).cwiseMax(Eigen::Vector2d::Constant(1e-12));
  const int m = flat.plane.faceCount();
  // About two faces per cell, with square-ish cells.
  const double cellsWanted = std::max(1.0, m / 2.0);
  columns_ = std::max(1, static_cast<int>(std::sqrt(cellsWanted * size_.x() / size_.y())));
  rows_ = std::max(1, static_cast<int>(cellsWanted / columns_));
  cells_.assign(static_cast<size_t>(columns_) * rows_, {});
  const auto column = [this](double x) {
    return std::clamp(static_cast<int>((x - origin_.x()) / size_.x() * columns_), 0, columns_ - 1);
  };
  const auto row = [this](double y)
  { return std::clamp(static_cast<int>((y - origin_.y()) / size_.y() * rows_), 0, rows_ - 1); };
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
    const int c0 = column(lo[0]), c1 = column(hi[0]);
    const int r0 = row(lo[1]), r1 = row(hi[1]);
    for (int r = r0; r <= r1; ++r)
    {
      for (int c = c0; c <= c1; ++c)
      {
        cells_[static_cast<size_t>(r) * columns_ + c].push_back(f);
      }
    }
  }
}

const Centreline& FlatNavigator::centrelineOf(int strip) const
{
  return centrelines_[std::clamp<size_t>(strip, 0, centrelines_.size() - 1)];
}

Eigen::Vector3d FlatNavigator::centrelinePoint(const SurfaceHit& hit) const
{
  return centrelineOf(hit.strip).at(hit.local.y());
}

FlatNavigator::~FlatNavigator() = default;

std::optional<SurfaceHit> FlatNavigator::hitAtParameter(const Eigen::Vector2d& parameter) const
{
  const double angle = parameter.x(), axial = parameter.y();
  const double tolerance = 1e-9 * size_.maxCoeff();
  if (angle < origin_.x() - tolerance || angle > origin_.x() + size_.x() + tolerance ||
      axial < origin_.y() - tolerance || axial > origin_.y() + size_.y() + tolerance)
  {
    return std::nullopt;
  }
  // Between strips, or above a short one: no surface.
  if (!flat_.strips.empty() &&
      std::none_of(flat_.strips.begin(), flat_.strips.end(),
                   [&](const FlatStrip& s) { return s.holds(parameter, tolerance); }))
  {
    return std::nullopt;
  }
  const int c =
      std::clamp(static_cast<int>((angle - origin_.x()) / size_.x() * columns_), 0, columns_ - 1);
  const int r =
      std::clamp(static_cast<int>((axial - origin_.y()) / size_.y() * rows_), 0, rows_ - 1);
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
  best.strip = flat_.stripOf(best.flatFace);
  best.point.setZero();
  best.outwardNormal.setZero();
  best.local.setZero();
  for (int k = 0; k < 3; ++k)
  {
    const int v = flat_.plane.F(best.flatFace, k);
    best.point += best.barycentric[k] * flat_.surface.row(v).transpose();
    best.outwardNormal += best.barycentric[k] * normals_.row(v).transpose();
    best.local += best.barycentric[k] * flat_.localOf(v);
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

void FlatNavigator::markSeen(const CameraPose& pose, double aspect, double maxDistance,
                             std::vector<char>& seen) const
{
  const int n = flat_.plane.vertexCount();
  seen.resize(static_cast<size_t>(n), 0);
  Eigen::Vector3d forward = pose.focalPoint - pose.position;
  if (!(forward.norm() > 0.0))
  {
    return;
  }
  forward.normalize();
  Eigen::Vector3d up = pose.viewUp - pose.viewUp.dot(forward) * forward;
  if (!(up.norm() > 1e-9))
  {
    up = forward.unitOrthogonal();
  }
  up.normalize();
  const Eigen::Vector3d right = forward.cross(up);
  const double tanV = std::tan(0.5 * pose.viewAngle * std::acos(-1.0) / 180.0);
  const double tanH = aspect * tanV;
  parallelFor(n, 0,
              [&](int v)
              {
                if (seen[static_cast<size_t>(v)])
                {
                  return;
                }
                const Eigen::Vector3d p = flat_.surface.row(v).transpose();
                const Eigen::Vector3d d = p - pose.position;
                const double z = d.dot(forward);
                if (z <= 0.0 || d.norm() > maxDistance || std::abs(d.dot(right)) > tanH * z ||
                    std::abs(d.dot(up)) > tanV * z)
                {
                  return;
                }
                // The wall seen from the lumen: its outward normal points away from the camera.
                if (normals_.row(v).dot(d) <= 0.0)
                {
                  return;
                }
                if (sees(pose.position, p))
                {
                  seen[static_cast<size_t>(v)] = 1;
                }
              });
}

double FlatNavigator::seenShare(const std::vector<char>& seen) const
{
  double all = 0.0, marked = 0.0;
  const TriangleMesh& plane = flat_.plane;
  for (int f = 0; f < plane.faceCount(); ++f)
  {
    const Eigen::Vector3d a = flat_.surface.row(plane.F(f, 0)).transpose();
    const Eigen::Vector3d b = flat_.surface.row(plane.F(f, 1)).transpose();
    const Eigen::Vector3d c = flat_.surface.row(plane.F(f, 2)).transpose();
    const double area = 0.5 * (b - a).cross(c - a).norm();
    all += area;
    int count = 0;
    for (int k = 0; k < 3; ++k)
    {
      const size_t v = static_cast<size_t>(plane.F(f, k));
      count += v < seen.size() && seen[v] ? 1 : 0;
    }
    marked += area * count / 3.0;
  }
  return all > 0.0 ? marked / all : 0.0;
}

CameraPose FlatNavigator::cameraFor(const SurfaceHit& hit) const
{
  CameraPose pose;
  pose.focalPoint = hit.point;
  pose.viewAngle = kEndoluminalViewAngle;
  const Centreline& centreline = centrelineOf(hit.strip);
  const Eigen::Vector3d centre = centreline.at(hit.local.y());
  const double radius = std::max((hit.point - centre).norm(), 1e-6);
  // A virtual colonoscopy view: the camera on the centreline some way back from the spot
  // (towards the first end, the way a reader flies), so that the spot is seen obliquely with
  // the folds around it; nearer, or ahead, where a fold hides it; at the spot's own centreline
  // point when nothing else sees it.
  const auto& axial = centreline.axial;
  const Eigen::Index samples = centreline.points.rows();
  const size_t at = std::min<size_t>(
      static_cast<size_t>(std::lower_bound(axial.begin(), axial.end(), hit.local.y()) -
                          axial.begin()),
      static_cast<size_t>(samples - 1));
  // The centreline point `distance` mm from the spot's, backwards (-1) or ahead (+1).
  const auto along = [&](double distance, int direction)
  {
    Eigen::Vector3d previous = centre;
    double walked = 0.0;
    // Backwards from the last sample before the spot, ahead from the first after it.
    const long first = direction < 0 ? static_cast<long>(at) - 1 : static_cast<long>(at);
    for (long i = first; i >= 0 && i < samples; i += direction)
    {
      const Eigen::Vector3d next = centreline.points.row(i).transpose();
      const double step = (next - previous).norm();
      if (walked + step >= distance)
      {
        return Eigen::Vector3d(previous + (next - previous) * ((distance - walked) / step));
      }
      walked += step;
      previous = next;
    }
    return previous;
  };
  const double back = std::clamp(1.5 * radius, kEndoluminalBack[0], kEndoluminalBack[1]);
  bool found = false;
  for (const int direction : {-1, 1})
  {
    for (const double fraction : {1.0, 0.6, 0.35})
    {
      const Eigen::Vector3d eye = along(fraction * back, direction);
      const double distance = (hit.point - eye).norm();
      if (distance >= 10.0 && sees(eye, hit.point))
      {
        pose.position = eye;
        found = true;
        break;
      }
    }
    if (found)
    {
      break;
    }
  }
  if (!found)
  {
    pose.position = centre;
  }
  if (!found && !sees(centre, hit.point))
  {
    pose.fallback = true;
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
  // View up: the centreline's direction where the camera looks across the lumen; where it looks
  // along it, the way from the centreline out to the spot (the spot's wall above).
  Eigen::Vector3d up = centreline.tangent(hit.local.y());
  if (std::abs(up.dot(view)) > 0.7)
  {
    up = hit.point - centre;
  }
  up -= up.dot(view) * view;
  if (up.norm() < 1e-6)
  {
    up = view.unitOrthogonal();
  }
  pose.viewUp = up.normalized();
  return pose;
}

} // namespace tubular
