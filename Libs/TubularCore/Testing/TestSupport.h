#pragma once

#include "Mesh/TriangleMesh.h"
#include "Parameterization/CylindricalMap.h"
#include "Shape/Correspondence.h"
#include "Spline/CylindricalSurface.h"

#include <Eigen/Core>

#include <cmath>
#include <functional>
#include <numeric>
#include <vector>

namespace tubular::test
{

/// A subject of the correspondence from its parameterization x(angle, axial) on
/// [0, 2 pi) x [0, h]: the B-spline fit of `samples` points with `around` control points around,
/// as TubularSSM fits its subjects.
inline shape::CorrespondenceSubject
fittedSubject(const std::function<Eigen::Vector3d(double, double)>& x, double h,
              int samples = 10000, int around = 16)
{
  const auto parameters = spline::uniformParameterSamples(samples, h);
  Eigen::Matrix<double, Eigen::Dynamic, 3> points(parameters.rows(), 3);
  for (Eigen::Index k = 0; k < parameters.rows(); ++k)
  {
    points.row(k) = x(parameters(k, 0), parameters(k, 1)).transpose();
  }
  shape::CorrespondenceSubject s;
  s.surface = spline::fitCylindricalSurface(parameters, points, around,
                                            spline::alongKnotCount(around, h), h);
  return s;
}

/// Largest circular difference between two angle vectors after removing their mean rotation.
inline double maxAngleDeviation(const Eigen::VectorXd& a, const Eigen::VectorXd& b)
{
  double sx = 0.0, sy = 0.0;
  for (Eigen::Index i = 0; i < a.size(); ++i)
  {
    const double d = std::remainder(a[i] - b[i], kTwoPi);
    sx += std::cos(d);
    sy += std::sin(d);
  }
  const double rotation = std::atan2(sy, sx);
  double worst = 0.0;
  for (Eigen::Index i = 0; i < a.size(); ++i)
  {
    worst = std::max(worst, std::abs(std::remainder(a[i] - b[i] - rotation, kTwoPi)));
  }
  return worst;
}

/// The mesh with its vertices renumbered by a fixed permutation and every face reversed.
inline TriangleMesh renumberedAndReversed(const TriangleMesh& mesh, std::vector<int>& newIndex)
{
  const int n = mesh.vertexCount();
  newIndex.resize(n);
  // A deterministic shuffle: multiply by a number coprime with n.
  int stride = 7919;
  while (std::gcd(stride, n) != 1)
  {
    ++stride;
  }
  for (int v = 0; v < n; ++v)
  {
    newIndex[v] = static_cast<int>((static_cast<long long>(v) * stride + 13) % n);
  }
  TriangleMesh result;
  result.V.resize(n, 3);
  for (int v = 0; v < n; ++v)
  {
    result.V.row(newIndex[v]) = mesh.V.row(v);
  }
  result.F.resize(mesh.faceCount(), 3);
  for (int f = 0; f < mesh.faceCount(); ++f)
  {
    result.F.row(f) << newIndex[mesh.F(f, 0)], newIndex[mesh.F(f, 2)], newIndex[mesh.F(f, 1)];
  }
  return result;
}

} // namespace tubular::test
