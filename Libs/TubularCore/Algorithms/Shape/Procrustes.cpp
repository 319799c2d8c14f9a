#include "Shape/Procrustes.h"

#include "Core/Errors.h"

#include <Eigen/LU>
#include <Eigen/SVD>

#include <string>

namespace tubular::shape
{

PointSet RigidMotion::apply(const PointSet& points) const
{
  return (points * rotation.transpose()).rowwise() + translation.transpose();
}

RigidMotion procrustes(const PointSet& source, const PointSet& target)
{
  if (source.rows() != target.rows())
  {
    throw InvalidInputError("rigid alignment: the point sets have " +
                            std::to_string(source.rows()) + " and " +
                            std::to_string(target.rows()) + " points");
  }
  if (source.rows() < 3)
  {
    throw InvalidInputError("rigid alignment needs at least 3 points");
  }
  const Eigen::RowVector3d cs = source.colwise().mean(), ct = target.colwise().mean();
  const Eigen::Matrix3d H = (source.rowwise() - cs).transpose() * (target.rowwise() - ct);
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  // R = V D U^T with D = diag(1, 1, sign det(V U^T)): the best rotation, never a reflection
  // (an almost planar set has a tiny third singular value, whose sign is what D fixes).
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0.0 ? -1.0 : 1.0;
  RigidMotion m;
  m.rotation = svd.matrixV() * D * svd.matrixU().transpose();
  m.translation = ct.transpose() - m.rotation * cs.transpose();
  return m;
}

} // namespace tubular::shape
