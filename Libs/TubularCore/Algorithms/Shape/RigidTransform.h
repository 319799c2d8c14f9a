#pragma once

// Rotations by quaternion (thesis §3.5.1, Eq. 3.20) in the form of errata E10: the rotation of
// q / |q|, so that any q != 0 is a rotation and the penalty (1 - |q|)^2 only fixes the gauge.

#include <Eigen/Core>

#include <array>
#include <cmath>

namespace tubular::shape
{

/// R(q / |q|) for q = (w, x, y, z).
inline Eigen::Matrix3d rotationOfQuaternion(const Eigen::Vector4d& q)
{
  const Eigen::Vector4d u = q / q.norm();
  const double w = u(0), x = u(1), y = u(2), z = u(3);
  Eigen::Matrix3d R;
  R << 1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y), //
      2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x),  //
      2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y);
  return R;
}

/// d R(q / |q|) / d q_m for m = 0..3, through the normalization.
inline std::array<Eigen::Matrix3d, 4> rotationDerivatives(const Eigen::Vector4d& q)
{
  const double n = q.norm();
  const Eigen::Vector4d u = q / n;
  const double w = u(0), x = u(1), y = u(2), z = u(3);
  // Derivatives with respect to the unit quaternion's components.
  std::array<Eigen::Matrix3d, 4> du;
  du[0] << 0, -2 * z, 2 * y, 2 * z, 0, -2 * x, -2 * y, 2 * x, 0;
  du[1] << 0, 2 * y, 2 * z, 2 * y, -4 * x, -2 * w, 2 * z, 2 * w, -4 * x;
  du[2] << -4 * y, 2 * x, 2 * w, 2 * x, 0, 2 * z, -2 * w, 2 * z, -4 * y;
  du[3] << -4 * z, -2 * w, 2 * x, 2 * w, -4 * z, 2 * y, 2 * x, 2 * y, 0;
  // d u / d q = (I - u u^T) / |q|.
  std::array<Eigen::Matrix3d, 4> out;
  for (int m = 0; m < 4; ++m)
  {
    out[m].setZero();
    for (int k = 0; k < 4; ++k)
    {
      const double dukdqm = ((k == m ? 1.0 : 0.0) - u(k) * u(m)) / n;
      out[m] += dukdqm * du[k];
    }
  }
  return out;
}

/// A unit quaternion (w, x, y, z) of a rotation matrix.
inline Eigen::Vector4d quaternionOfRotation(const Eigen::Matrix3d& R)
{
  Eigen::Vector4d q;
  const double trace = R.trace();
  if (trace > 0.0)
  {
    const double s = 2.0 * std::sqrt(1.0 + trace);
    q << 0.25 * s, (R(2, 1) - R(1, 2)) / s, (R(0, 2) - R(2, 0)) / s, (R(1, 0) - R(0, 1)) / s;
  }
  else if (R(0, 0) > R(1, 1) && R(0, 0) > R(2, 2))
  {
    const double s = 2.0 * std::sqrt(1.0 + R(0, 0) - R(1, 1) - R(2, 2));
    q << (R(2, 1) - R(1, 2)) / s, 0.25 * s, (R(0, 1) + R(1, 0)) / s, (R(0, 2) + R(2, 0)) / s;
  }
  else if (R(1, 1) > R(2, 2))
  {
    const double s = 2.0 * std::sqrt(1.0 + R(1, 1) - R(0, 0) - R(2, 2));
    q << (R(0, 2) - R(2, 0)) / s, (R(0, 1) + R(1, 0)) / s, 0.25 * s, (R(1, 2) + R(2, 1)) / s;
  }
  else
  {
    const double s = 2.0 * std::sqrt(1.0 + R(2, 2) - R(0, 0) - R(1, 1));
    q << (R(1, 0) - R(0, 1)) / s, (R(0, 2) + R(2, 0)) / s, (R(1, 2) + R(2, 1)) / s, 0.25 * s;
  }
  return q.normalized();
}

} // namespace tubular::shape
