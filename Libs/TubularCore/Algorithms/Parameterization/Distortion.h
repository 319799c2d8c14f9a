#pragma once

#include "Mesh/TriangleMesh.h"
#include "Parameterization/CylindricalMap.h"

#include <Eigen/Core>

#include <array>
#include <vector>

namespace tubular
{

/// Distortion of a cylindrical map, per face and in total (Eqs. 2.25-2.28 with the
/// corrections of the errata: every total is area weighted, and the singular values of the
/// Jacobian are divided by sqrt(2*pi*h / A_M), so that an isometry scores 1 everywhere).
struct DistortionReport
{
  /// #F values of each measure; 0 for degenerate faces.
  Eigen::VectorXd dirichlet; // (gamma^2 + Gamma^2) / 2
  Eigen::VectorXd stretch;   // sqrt(2)/4 (sqrt(gamma^2 + Gamma^2) + sqrt(1/gamma^2 + 1/Gamma^2))
  Eigen::VectorXd area;      // (gamma Gamma + 1 / (gamma Gamma)) / 2
  Eigen::VectorXd angle;     // (gamma / Gamma + Gamma / gamma) / 2
  /// Area-weighted means over the non-degenerate faces.
  double totalDirichlet = 0.0;
  double totalStretch = 0.0;
  double totalArea = 0.0;
  double totalAngle = 0.0;
  /// Faces whose image is reversed (negative orientation on the cylinder).
  std::vector<int> flippedFaces;
  /// Faces with (numerically) zero area on the surface or on the cylinder; left out of totals.
  std::vector<int> degenerateFaces;
};

/// Singular values (larger first) of the Jacobian of the affine map taking the surface triangle
/// to its parameter triangle, and the sign of its determinant.
struct FaceJacobian
{
  double largest = 0.0;
  double smallest = 0.0;
  double determinant = 0.0;
};

/// Angles of the corners of face f, unwrapped to the branch of corner 0 (the angle is periodic;
/// a face spans less than half a turn).
std::array<double, 3> unwrappedFaceAngles(const Faces& F, const ParameterCoordinates& uv, int f);

/// Jacobian of the parameterization restricted to face f (unscaled).
FaceJacobian faceJacobian(const TriangleMesh& mesh, const ParameterCoordinates& uv, int f);

/// Measures the distortion of `map` on `mesh`. Requires #V rows in map.uv and map.length > 0.
DistortionReport measureDistortion(const TriangleMesh& mesh, const CylindricalMap& map);

} // namespace tubular
