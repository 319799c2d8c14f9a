#pragma once

// Cylindrical cubic B-spline surfaces (thesis §3.3.2, Eqs. 3.4-3.6 with errata E7): a smooth
// approximation of a parameterized tube, periodic in the angle, evaluated with its partial
// derivatives for the gradient-based correspondence optimization.

#include <Eigen/Core>

namespace tubular::spline
{

/// x(u) = sum_ij beta(u0/D0 - i) beta(u1/D1 - j) p_ij on [0, 2 pi) x [0, h], with `around`
/// knots around (D0 = 2 pi / around; control points periodic, Eq. 3.5) and `along` knots on
/// [0, h] (D1 = h / (along - 1), errata E7), so `around` x (`along` + 2) control points.
struct CylindricalSurface
{
  int around = 0;
  int along = 0;
  double length = 0.0;
  /// Row (i * (along + 2) + j + 1) is p_ij, i = 0 .. around - 1, j = -1 .. along.
  Eigen::Matrix<double, Eigen::Dynamic, 3> control;

  int controlIndex(int i, int j) const { return i * (along + 2) + j + 1; }
  Eigen::Vector3d point(double angle, double axial) const;
  /// The point and its derivatives with respect to the angle and the axial coordinate.
  Eigen::Vector3d point(double angle, double axial, Eigen::Vector3d& dAngle,
                        Eigen::Vector3d& dAxial) const;
};

/// The least-squares surface through samples (angle, axial) -> point (Eq. 3.6, solved from
/// the normal equations). Throws InvalidInputError for a bad grid, too few samples or a sample
/// outside [0, h]; SolverError when the samples leave control points undetermined.
CylindricalSurface fitCylindricalSurface(const Eigen::Matrix<double, Eigen::Dynamic, 2>& parameters,
                                         const Eigen::Matrix<double, Eigen::Dynamic, 3>& points,
                                         int around, int along, double length);

/// `count` parameter locations spread uniformly over [0, 2 pi) x [0, h]: a grid of cell
/// centres, about square in the cylinder's metric.
Eigen::Matrix<double, Eigen::Dynamic, 2> uniformParameterSamples(int count, double length);

/// Knot counts of the surface grid "around x around * h / 2 pi" (errata E20) with square cells:
/// `around` knots around and max(4, round(around * h / 2 pi) + 1) along, so that the spacing
/// h / (along - 1) along equals 2 pi / around around (to rounding).
int alongKnotCount(int around, double length);

} // namespace tubular::spline
