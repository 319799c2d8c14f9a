#pragma once

// Where a point of the cylinder lies on a parameterized tube: the face of the map that holds
// (angle, axial) and the barycentric coordinates there, so that the piecewise-linear
// parameterization x(u) (thesis §3.3.1) can be sampled at any u.

#include "Mesh/TriangleMesh.h"
#include "Parameterization/CylindricalMap.h"

#include <Eigen/Core>

#include <vector>

namespace tubular::shape
{

struct ParameterHit
{
  int face = -1;
  Eigen::Vector3d barycentric = Eigen::Vector3d::Zero();
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
};

class ParameterLocator
{
public:
  /// Keeps references to the mesh and the map: they must outlive the locator. The map must
  /// have no flipped faces (a one-to-one map).
  ParameterLocator(const TriangleMesh& mesh, const CylindricalMap& map);

  /// The surface point at (angle, axial); axial is clamped to [0, h]. Always finds a face (the
  /// nearest one when numerical error leaves the point just outside every face).
  ParameterHit locate(double angle, double axial) const;

  /// x(u) at each row of `parameters` (angle, axial).
  Eigen::Matrix<double, Eigen::Dynamic, 3>
  sample(const Eigen::Matrix<double, Eigen::Dynamic, 2>& parameters) const;

private:
  int bucketOf(int i, int j) const { return j * around_ + i; }
  const TriangleMesh& mesh_;
  const CylindricalMap& map_;
  int around_ = 1, along_ = 1;
  double cellAngle_ = 1.0, cellAxial_ = 1.0;
  std::vector<int> start_, faces_;          // faces of bucket b: faces_[start_[b] .. start_[b + 1])
  std::vector<Eigen::Vector3d> faceAngles_; // unwrapped angles of each face's corners
};

} // namespace tubular::shape
