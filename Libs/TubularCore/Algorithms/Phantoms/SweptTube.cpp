#include "Phantoms/SweptTube.h"

#include "Core/Errors.h"
#include "Parameterization/CylindricalMap.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <vector>

namespace tubular::phantoms
{

namespace
{

// Rotation-minimizing frames by double reflection (Wang, Juettler, Zheng, Liu 2008).
std::vector<SweepFrame> rotationMinimizingFrames(const SweepSpec& spec, int samples)
{
  std::vector<SweepFrame> frames(samples);
  const double ds = 1e-5;
  for (int j = 0; j < samples; ++j)
  {
    const double s = samples > 1 ? static_cast<double>(j) / (samples - 1) : 0.0;
    frames[j].centre = spec.centre(s);
    const double s0 = std::max(0.0, s - ds), s1 = std::min(1.0, s + ds);
    frames[j].tangent = (spec.centre(s1) - spec.centre(s0)).normalized();
  }
  const Eigen::Vector3d t0 = frames[0].tangent;
  Eigen::Vector3d helper =
      std::abs(t0.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  frames[0].normal = (helper - helper.dot(t0) * t0).normalized();
  frames[0].binormal = t0.cross(frames[0].normal);
  for (int j = 0; j + 1 < samples; ++j)
  {
    const Eigen::Vector3d v1 = frames[j + 1].centre - frames[j].centre;
    const double c1 = v1.squaredNorm();
    Eigen::Vector3d rL = frames[j].normal, tL = frames[j].tangent;
    if (c1 > 0.0)
    {
      rL -= 2.0 / c1 * v1.dot(rL) * v1;
      tL -= 2.0 / c1 * v1.dot(tL) * v1;
    }
    const Eigen::Vector3d v2 = frames[j + 1].tangent - tL;
    const double c2 = v2.squaredNorm();
    Eigen::Vector3d r = rL;
    if (c2 > 0.0)
    {
      r -= 2.0 / c2 * v2.dot(rL) * v2;
    }
    const Eigen::Vector3d t = frames[j + 1].tangent;
    frames[j + 1].normal = (r - r.dot(t) * t).normalized();
    frames[j + 1].binormal = t.cross(frames[j + 1].normal);
  }
  return frames;
}

} // namespace

std::vector<SweepFrame> sweepFrames(const SweepSpec& spec)
{
  return rotationMinimizingFrames(spec, spec.along);
}

namespace
{

SweepFrame interpolatedFrame(const std::vector<SweepFrame>& frames, double s)
{
  const double x = std::clamp(s, 0.0, 1.0) * (frames.size() - 1);
  const size_t j = std::min(frames.size() - 2, static_cast<size_t>(x));
  const double t = x - j;
  SweepFrame f;
  f.centre = (1.0 - t) * frames[j].centre + t * frames[j + 1].centre;
  f.tangent = ((1.0 - t) * frames[j].tangent + t * frames[j + 1].tangent).normalized();
  f.normal = (1.0 - t) * frames[j].normal + t * frames[j + 1].normal;
  f.normal = (f.normal - f.normal.dot(f.tangent) * f.tangent).normalized();
  f.binormal = f.tangent.cross(f.normal);
  return f;
}

} // namespace

Eigen::Vector3d sweepDirection(const std::vector<SweepFrame>& frames, double theta, double s)
{
  const SweepFrame f = interpolatedFrame(frames, s);
  return std::cos(theta) * f.normal + std::sin(theta) * f.binormal;
}

Eigen::Vector3d sweepPoint(const SweepSpec& spec, const std::vector<SweepFrame>& frames,
                           double theta, double s)
{
  const SweepFrame f = interpolatedFrame(frames, s);
  return f.centre +
         spec.radius(theta, s) * (std::cos(theta) * f.normal + std::sin(theta) * f.binormal);
}

double sweepAngle(const SweepSpec& spec, int i, int j)
{
  const double step = kTwoPi / spec.around;
  return step * i + (spec.staggered ? 0.5 * step * j : 0.0);
}

TriangleMesh sweepTube(const SweepSpec& spec)
{
  if (spec.around < 3 || spec.along < 2 || (spec.closed && spec.along < 3))
  {
    throw InvalidInputError("a swept tube needs at least 3 vertices around and 2 rings");
  }
  const std::vector<SweepFrame> frames = sweepFrames(spec);
  const int firstRing = spec.closed ? 1 : 0;
  const int lastRing = spec.closed ? spec.along - 2 : spec.along - 1;
  const int rings = lastRing - firstRing + 1;
  const int poles = spec.closed ? 2 : 0;
  TriangleMesh mesh;
  mesh.V.resize(static_cast<Eigen::Index>(rings) * spec.around + poles, 3);
  const auto index = [&](int i, int j)
  { return (j - firstRing) * spec.around + (i % spec.around); };
  for (int j = firstRing; j <= lastRing; ++j)
  {
    const double s = static_cast<double>(j) / (spec.along - 1);
    const SweepFrame& f = frames[j];
    for (int i = 0; i < spec.around; ++i)
    {
      const double theta = sweepAngle(spec, i, j);
      const Eigen::Vector3d direction = std::cos(theta) * f.normal + std::sin(theta) * f.binormal;
      mesh.V.row(index(i, j)) = (f.centre + spec.radius(theta, s) * direction).transpose();
    }
  }
  std::vector<Eigen::Vector3i> faces;
  faces.reserve(static_cast<size_t>(2) * spec.around * spec.along);
  for (int j = firstRing; j < lastRing; ++j)
  {
    for (int i = 0; i < spec.around; ++i)
    {
      const int a = index(i, j), b = index(i + 1, j), c = index(i + 1, j + 1), d = index(i, j + 1);
      if (spec.staggered)
      {
        faces.emplace_back(a, b, d);
        faces.emplace_back(b, c, d);
      }
      else
      {
        faces.emplace_back(a, b, c);
        faces.emplace_back(a, c, d);
      }
    }
  }
  if (spec.closed)
  {
    const int south = rings * spec.around, north = south + 1;
    mesh.V.row(south) = frames.front().centre.transpose();
    mesh.V.row(north) = frames.back().centre.transpose();
    for (int i = 0; i < spec.around; ++i)
    {
      faces.emplace_back(south, index(i + 1, firstRing), index(i, firstRing));
      faces.emplace_back(north, index(i, lastRing), index(i + 1, lastRing));
    }
  }
  mesh.F.resize(static_cast<Eigen::Index>(faces.size()), 3);
  for (size_t k = 0; k < faces.size(); ++k)
  {
    mesh.F.row(static_cast<Eigen::Index>(k)) = faces[k].transpose();
  }
  return mesh;
}

} // namespace tubular::phantoms
