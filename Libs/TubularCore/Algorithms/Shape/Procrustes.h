#pragma once

// The rigid motion that best moves one set of corresponding points onto another (Kabsch, the
// reflection removed): for the rigid starts of the correspondence, the plates' regions of
// contact and the model fits.

#include <Eigen/Core>

namespace tubular::shape
{

/// n x 3 points, one per row, in a fixed order.
using PointSet = Eigen::Matrix<double, Eigen::Dynamic, 3>;

/// x -> R x + t.
struct RigidMotion
{
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  PointSet apply(const PointSet& points) const;
};

/// The rotation (det +1) and translation that move `source` onto `target` in the least-squares
/// sense. Throws InvalidInputError for sets of different sizes or fewer than 3 points.
RigidMotion procrustes(const PointSet& source, const PointSet& target);

} // namespace tubular::shape
