#pragma once

#include "Mesh/TriangleMesh.h"
#include "Parameterization/CylindricalMap.h"

#include <Eigen/Core>

#include <vector>

namespace tubular
{

/// The centreline of a parameterized tube: c(t) = (1 / 2 pi) integral of x(s, t) ds over the
/// angle s (Eq. 4.5), sampled at increasing axial coordinates t.
struct Centreline
{
  std::vector<double> axial;
  /// One row per sample (RAS mm).
  Vertices points;

  /// c(t), linearly interpolated between samples and clamped to [0, h].
  Eigen::Vector3d at(double t) const;
  /// Unit tangent dc/dt at t (a finite difference of the samples).
  Eigen::Vector3d tangent(double t) const;
};

/// Samples the centreline at `samples` axial levels from 0 to h (both ends included; 0 chooses
/// about one sample per 2*pi/64 of axial length, at least 16). The integral is exact for the
/// piecewise-linear map: along each iso-axial segment inside a face, x and s are both linear.
Centreline computeCentreline(const TriangleMesh& mesh, const CylindricalMap& map, int samples = 0);

} // namespace tubular
