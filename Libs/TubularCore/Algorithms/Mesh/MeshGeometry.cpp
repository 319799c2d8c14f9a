#include "Mesh/MeshGeometry.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

namespace tubular
{

Eigen::VectorXd faceAreas(const TriangleMesh& mesh)
{
  Eigen::VectorXd areas(mesh.faceCount());
  for (int f = 0; f < mesh.faceCount(); ++f)
  {
    const Eigen::Vector3d a = mesh.V.row(mesh.F(f, 0));
    const Eigen::Vector3d b = mesh.V.row(mesh.F(f, 1));
    const Eigen::Vector3d c = mesh.V.row(mesh.F(f, 2));
    areas[f] = 0.5 * (b - a).cross(c - a).norm();
  }
  return areas;
}

double surfaceArea(const TriangleMesh& mesh)
{
  return faceAreas(mesh).sum();
}

double boundingBoxDiagonal(const TriangleMesh& mesh)
{
  if (mesh.vertexCount() == 0)
  {
    return 0.0;
  }
  return (mesh.V.colwise().maxCoeff() - mesh.V.colwise().minCoeff()).norm();
}

double meanEdgeLength(const TriangleMesh& mesh)
{
  if (mesh.faceCount() == 0)
  {
    return 0.0;
  }
  double total = 0.0;
  for (int f = 0; f < mesh.faceCount(); ++f)
  {
    for (int k = 0; k < 3; ++k)
    {
      total += (mesh.V.row(mesh.F(f, k)) - mesh.V.row(mesh.F(f, (k + 1) % 3))).norm();
    }
  }
  return total / (3.0 * mesh.faceCount());
}

PrincipalAxes principalAxes(const TriangleMesh& mesh)
{
  PrincipalAxes result;
  const Eigen::VectorXd areas = faceAreas(mesh);
  const double total = areas.sum();
  if (total <= 0.0)
  {
    return result;
  }
  // Second moments of the surface: each triangle contributes its exact covariance.
  Eigen::Vector3d first = Eigen::Vector3d::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
  for (int f = 0; f < mesh.faceCount(); ++f)
  {
    const Eigen::Vector3d a = mesh.V.row(mesh.F(f, 0));
    const Eigen::Vector3d b = mesh.V.row(mesh.F(f, 1));
    const Eigen::Vector3d c = mesh.V.row(mesh.F(f, 2));
    const Eigen::Vector3d s = a + b + c;
    first += areas[f] * s / 3.0;
    second += areas[f] / 12.0 *
              (s * s.transpose() + a * a.transpose() + b * b.transpose() + c * c.transpose());
  }
  result.centroid = first / total;
  const Eigen::Matrix3d covariance = second / total - result.centroid * result.centroid.transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance);
  // Eigen sorts ascending; reverse to put the largest spread first.
  for (int k = 0; k < 3; ++k)
  {
    result.axes.col(k) = solver.eigenvectors().col(2 - k);
    result.variances[k] = solver.eigenvalues()[2 - k];
  }
  if (result.axes.determinant() < 0.0)
  {
    result.axes.col(2) = -result.axes.col(2);
  }
  return result;
}

Eigen::Vector3d loopCentroid(const TriangleMesh& mesh, const std::vector<int>& loop)
{
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double length = 0.0;
  for (size_t i = 0; i < loop.size(); ++i)
  {
    const Eigen::Vector3d a = mesh.V.row(loop[i]);
    const Eigen::Vector3d b = mesh.V.row(loop[(i + 1) % loop.size()]);
    const double l = (b - a).norm();
    sum += l * 0.5 * (a + b);
    length += l;
  }
  if (length <= 0.0)
  {
    sum.setZero();
    for (int v : loop)
    {
      sum += mesh.V.row(v).transpose();
    }
    return sum / static_cast<double>(loop.size());
  }
  return sum / length;
}

double loopLength(const TriangleMesh& mesh, const std::vector<int>& loop)
{
  double length = 0.0;
  for (size_t i = 0; i < loop.size(); ++i)
  {
    length += (mesh.V.row(loop[(i + 1) % loop.size()]) - mesh.V.row(loop[i])).norm();
  }
  return length;
}

double cappedSignedVolume(const TriangleMesh& mesh, const std::vector<std::vector<int>>& loops)
{
  // Volume relative to the mesh centroid to limit cancellation far from the origin.
  const Eigen::Vector3d origin = mesh.V.colwise().mean();
  double sixTimesVolume = 0.0;
  for (int f = 0; f < mesh.faceCount(); ++f)
  {
    const Eigen::Vector3d a = mesh.V.row(mesh.F(f, 0)).transpose() - origin;
    const Eigen::Vector3d b = mesh.V.row(mesh.F(f, 1)).transpose() - origin;
    const Eigen::Vector3d c = mesh.V.row(mesh.F(f, 2)).transpose() - origin;
    sixTimesVolume += a.dot(b.cross(c));
  }
  // Loops run along the faces' edge directions; a cap traverses each edge backwards.
  for (const auto& loop : loops)
  {
    const Eigen::Vector3d centre = loopCentroid(mesh, loop) - origin;
    for (size_t i = 0; i < loop.size(); ++i)
    {
      const Eigen::Vector3d a = mesh.V.row(loop[i]).transpose() - origin;
      const Eigen::Vector3d b = mesh.V.row(loop[(i + 1) % loop.size()]).transpose() - origin;
      sixTimesVolume += b.dot(a.cross(centre));
    }
  }
  return sixTimesVolume / 6.0;
}

} // namespace tubular
