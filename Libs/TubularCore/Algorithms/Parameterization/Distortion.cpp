#include "Parameterization/Distortion.h"

#include "Core/Errors.h"
#include "Mesh/MeshGeometry.h"

#include <Eigen/Geometry>

#include <cmath>

namespace tubular
{

std::array<double, 3> unwrappedFaceAngles(const Faces& F, const ParameterCoordinates& uv, int f)
{
  std::array<double, 3> angles;
  const double reference = uv(F(f, 0), 0);
  for (int k = 0; k < 3; ++k)
  {
    const double a = uv(F(f, k), 0);
    angles[k] = a + kTwoPi * std::round((reference - a) / kTwoPi);
  }
  return angles;
}

FaceJacobian faceJacobian(const TriangleMesh& mesh, const ParameterCoordinates& uv, int f)
{
  const Eigen::Vector3d x0 = mesh.V.row(mesh.F(f, 0));
  const Eigen::Vector3d d1 = mesh.V.row(mesh.F(f, 1)).transpose() - x0;
  const Eigen::Vector3d d2 = mesh.V.row(mesh.F(f, 2)).transpose() - x0;
  FaceJacobian jacobian;
  const double length1 = d1.norm();
  const Eigen::Vector3d normal = d1.cross(d2);
  if (length1 == 0.0 || normal.norm() == 0.0)
  {
    return jacobian;
  }
  // Surface triangle in an orthonormal frame of its plane.
  const Eigen::Vector3d e1 = d1 / length1;
  const Eigen::Vector3d e2 = normal.normalized().cross(e1);
  Eigen::Matrix2d P;
  P << length1, d2.dot(e1), 0.0, d2.dot(e2);
  const std::array<double, 3> angle = unwrappedFaceAngles(mesh.F, uv, f);
  Eigen::Matrix2d Q;
  Q << angle[1] - angle[0], angle[2] - angle[0], uv(mesh.F(f, 1), 1) - uv(mesh.F(f, 0), 1),
      uv(mesh.F(f, 2), 1) - uv(mesh.F(f, 0), 1);
  const Eigen::Matrix2d J = Q * P.inverse();
  // Closed-form singular values of a 2x2 matrix.
  const double e = 0.5 * (J(0, 0) + J(1, 1));
  const double ff = 0.5 * (J(0, 0) - J(1, 1));
  const double g = 0.5 * (J(1, 0) + J(0, 1));
  const double h = 0.5 * (J(1, 0) - J(0, 1));
  const double q = std::hypot(e, h);
  const double r = std::hypot(ff, g);
  jacobian.largest = q + r;
  jacobian.smallest = std::abs(q - r);
  jacobian.determinant = J.determinant();
  return jacobian;
}

DistortionReport measureDistortion(const TriangleMesh& mesh, const CylindricalMap& map)
{
  if (map.uv.rows() != mesh.vertexCount() || !(map.length > 0.0))
  {
    throw InvalidInputError("the cylindrical map does not match the mesh (" +
                            std::to_string(map.uv.rows()) + " coordinates for " +
                            std::to_string(mesh.vertexCount()) + " vertices, length " +
                            std::to_string(map.length) + ")");
  }
  const int m = mesh.faceCount();
  const Eigen::VectorXd areas = faceAreas(mesh);
  const double surface = areas.sum();
  const double scale = std::sqrt(kTwoPi * map.length / surface);
  DistortionReport report;
  report.dirichlet = Eigen::VectorXd::Zero(m);
  report.stretch = Eigen::VectorXd::Zero(m);
  report.area = Eigen::VectorXd::Zero(m);
  report.angle = Eigen::VectorXd::Zero(m);
  double weight = 0.0;
  for (int f = 0; f < m; ++f)
  {
    const FaceJacobian j = faceJacobian(mesh, map.uv, f);
    const double Gamma = j.largest / scale;
    const double gamma = j.smallest / scale;
    if (areas[f] <= 0.0 || !(gamma > 1e-12 * Gamma) || !std::isfinite(Gamma))
    {
      report.degenerateFaces.push_back(f);
      continue;
    }
    if (j.determinant < 0.0)
    {
      report.flippedFaces.push_back(f);
    }
    const double sum2 = gamma * gamma + Gamma * Gamma;
    report.dirichlet[f] = 0.5 * sum2;
    report.stretch[f] =
        std::sqrt(2.0) / 4.0 *
        (std::sqrt(sum2) + std::sqrt(1.0 / (gamma * gamma) + 1.0 / (Gamma * Gamma)));
    report.area[f] = 0.5 * (gamma * Gamma + 1.0 / (gamma * Gamma));
    report.angle[f] = 0.5 * (gamma / Gamma + Gamma / gamma);
    report.totalDirichlet += areas[f] * report.dirichlet[f];
    report.totalStretch += areas[f] * report.stretch[f];
    report.totalArea += areas[f] * report.area[f];
    report.totalAngle += areas[f] * report.angle[f];
    weight += areas[f];
  }
  if (weight > 0.0)
  {
    report.totalDirichlet /= weight;
    report.totalStretch /= weight;
    report.totalArea /= weight;
    report.totalAngle /= weight;
  }
  return report;
}

} // namespace tubular
