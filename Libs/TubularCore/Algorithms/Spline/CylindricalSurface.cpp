#include "Spline/CylindricalSurface.h"

#include "Core/Errors.h"
#include "Parameterization/CylindricalMap.h"
#include "Spline/CubicBSpline.h"

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include <cmath>
#include <string>
#include <vector>

namespace tubular::spline
{

namespace
{

struct SurfaceSpan
{
  Span angle;
  Span axial;
};

SurfaceSpan surfaceSpan(const CylindricalSurface& s, double angle, double axial)
{
  const double d0 = kTwoPi / s.around;
  const double d1 = s.length / (s.along - 1);
  return {span(wrapAngle(angle) / d0), span(axial / d1, s.along - 2)};
}

} // namespace

Eigen::Vector3d CylindricalSurface::point(double angle, double axial) const
{
  const SurfaceSpan sp = surfaceSpan(*this, angle, axial);
  Eigen::Vector3d x = Eigen::Vector3d::Zero();
  for (int a = 0; a < 4; ++a)
  {
    const int i = wrapIndex(sp.angle.first + a, around);
    for (int b = 0; b < 4; ++b)
    {
      x += (sp.angle.value[a] * sp.axial.value[b]) *
           control.row(controlIndex(i, sp.axial.first + b)).transpose();
    }
  }
  return x;
}

Eigen::Vector3d CylindricalSurface::point(double angle, double axial, Eigen::Vector3d& dAngle,
                                          Eigen::Vector3d& dAxial) const
{
  const SurfaceSpan sp = surfaceSpan(*this, angle, axial);
  const double d0 = kTwoPi / around;
  const double d1 = length / (along - 1);
  Eigen::Vector3d x = Eigen::Vector3d::Zero();
  dAngle.setZero();
  dAxial.setZero();
  for (int a = 0; a < 4; ++a)
  {
    const int i = wrapIndex(sp.angle.first + a, around);
    for (int b = 0; b < 4; ++b)
    {
      const Eigen::Vector3d p = control.row(controlIndex(i, sp.axial.first + b)).transpose();
      x += (sp.angle.value[a] * sp.axial.value[b]) * p;
      dAngle += (sp.angle.derivative[a] * sp.axial.value[b] / d0) * p;
      dAxial += (sp.angle.value[a] * sp.axial.derivative[b] / d1) * p;
    }
  }
  return x;
}

CylindricalSurface fitCylindricalSurface(const Eigen::Matrix<double, Eigen::Dynamic, 2>& parameters,
                                         const Eigen::Matrix<double, Eigen::Dynamic, 3>& points,
                                         int around, int along, double length)
{
  if (around < 3 || along < 2 || !(length > 0.0) || !std::isfinite(length))
  {
    throw InvalidInputError("a cylindrical B-spline needs at least 3 x 2 knots and a positive "
                            "length (got " +
                            std::to_string(around) + " x " + std::to_string(along) + ")");
  }
  if (parameters.rows() != points.rows())
  {
    throw InvalidInputError("B-spline fit: " + std::to_string(parameters.rows()) +
                            " parameter locations for " + std::to_string(points.rows()) +
                            " points");
  }
  CylindricalSurface surface;
  surface.around = around;
  surface.along = along;
  surface.length = length;
  const int unknowns = around * (along + 2);
  if (points.rows() < unknowns)
  {
    throw InvalidInputError("B-spline fit: " + std::to_string(points.rows()) +
                            " samples cannot determine " + std::to_string(unknowns) +
                            " control points");
  }
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(static_cast<size_t>(points.rows()) * 16);
  for (Eigen::Index k = 0; k < parameters.rows(); ++k)
  {
    const double axial = parameters(k, 1);
    if (!(axial >= -1e-9 * length && axial <= length * (1.0 + 1e-9)))
    {
      throw InvalidInputError("B-spline fit: sample " + std::to_string(k) +
                              " lies outside the axial range [0, h]");
    }
    const SurfaceSpan sp = surfaceSpan(surface, parameters(k, 0), axial);
    for (int a = 0; a < 4; ++a)
    {
      const int i = wrapIndex(sp.angle.first + a, around);
      for (int b = 0; b < 4; ++b)
      {
        entries.emplace_back(static_cast<int>(k), surface.controlIndex(i, sp.axial.first + b),
                             sp.angle.value[a] * sp.axial.value[b]);
      }
    }
  }
  Eigen::SparseMatrix<double> B(static_cast<int>(points.rows()), unknowns);
  B.setFromTriplets(entries.begin(), entries.end());
  const Eigen::SparseMatrix<double> normal = B.transpose() * B;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(normal);
  if (solver.info() != Eigen::Success ||
      (solver.vectorD().array() <= 1e-12 * normal.diagonal().maxCoeff()).any())
  {
    throw SolverError("B-spline fit: the samples leave some control points undetermined (use "
                      "more samples or fewer knots)");
  }
  const Eigen::MatrixXd rhs = B.transpose() * points;
  surface.control = solver.solve(rhs);
  return surface;
}

Eigen::Matrix<double, Eigen::Dynamic, 2> uniformParameterSamples(int count, double length)
{
  const int around = std::max(3, static_cast<int>(std::lround(std::sqrt(count * kTwoPi / length))));
  const int along = std::max(2, static_cast<int>(std::lround(static_cast<double>(count) / around)));
  Eigen::Matrix<double, Eigen::Dynamic, 2> samples(around * along, 2);
  for (int j = 0; j < along; ++j)
  {
    for (int i = 0; i < around; ++i)
    {
      samples(j * around + i, 0) = (i + 0.5) * kTwoPi / around;
      samples(j * around + i, 1) = (j + 0.5) * length / along;
    }
  }
  return samples;
}

int alongKnotCount(int around, double length)
{
  // along - 1 intervals of h / (along - 1) against around intervals of 2 pi / around: square
  // cells (errata E20; "around x around h / 2 pi" counted the knots, not the intervals).
  return std::max(4, static_cast<int>(std::lround(around * length / kTwoPi)) + 1);
}

} // namespace tubular::spline
