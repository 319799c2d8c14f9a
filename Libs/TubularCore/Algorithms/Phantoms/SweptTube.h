#pragma once

#include "Mesh/TriangleMesh.h"

#include <Eigen/Core>

#include <functional>
#include <vector>

namespace tubular::phantoms
{

/// A surface swept along a centreline: the vertex of ring j (s = j / (along - 1)) at angle
/// theta_i = 2*pi*i/around (+ a twist) lies at c(s) + r(theta, s) (cos theta N(s) +
/// sin theta B(s)), with (T, N, B) a rotation-minimizing frame. Faces are oriented outward and
/// the frame (angle, axial, normal) is right-handed, so the first ring is the first end.
struct SweepSpec
{
  int around = 64;
  int along = 64;
  std::function<Eigen::Vector3d(double s)> centre;
  std::function<double(double theta, double s)> radius;
  /// Rotate each ring by half an angular step relative to the previous one (nearly equilateral
  /// triangles); false gives aligned rings and quads split into two triangles.
  bool staggered = true;
  /// Close both ends with a single pole vertex (a closed genus-0 surface); the radius should
  /// vanish at s = 0 and s = 1.
  bool closed = false;
};

TriangleMesh sweepTube(const SweepSpec& spec);

/// The centreline point and rotation-minimizing frame of a sweep at its rings.
struct SweepFrame
{
  Eigen::Vector3d centre, tangent, normal, binormal;
};
std::vector<SweepFrame> sweepFrames(const SweepSpec& spec);

/// The point of the swept surface at (theta, s), for any s in [0, 1], with the frame
/// interpolated between the rings of `frames`.
Eigen::Vector3d sweepPoint(const SweepSpec& spec, const std::vector<SweepFrame>& frames,
                           double theta, double s);
/// The unit direction from the centreline at (theta, s) (the outward wall normal of a round
/// tube).
Eigen::Vector3d sweepDirection(const std::vector<SweepFrame>& frames, double theta, double s);

/// Angle of ring j's vertex i (the twist included), as sweepTube places it.
double sweepAngle(const SweepSpec& spec, int i, int j);

} // namespace tubular::phantoms
