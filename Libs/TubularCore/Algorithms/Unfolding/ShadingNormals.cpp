#include "Unfolding/ShadingNormals.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

namespace tubular
{

Eigen::MatrixX3d vertexNormals(const TriangleMesh& mesh)
{
  Eigen::MatrixX3d normals = Eigen::MatrixX3d::Zero(mesh.vertexCount(), 3);
  for (int f = 0; f < mesh.faceCount(); ++f)
  {
    const Eigen::Vector3d a = mesh.V.row(mesh.F(f, 0)), b = mesh.V.row(mesh.F(f, 1)),
                          c = mesh.V.row(mesh.F(f, 2));
    const Eigen::RowVector3d n =
        (b - a).cross(c - a).transpose(); // twice the area times the normal
    for (int k = 0; k < 3; ++k)
    {
      normals.row(mesh.F(f, k)) += n;
    }
  }
  for (int v = 0; v < mesh.vertexCount(); ++v)
  {
    const double length = normals.row(v).norm();
    if (length > 0.0)
    {
      normals.row(v) /= length;
    }
  }
  return normals;
}

Eigen::MatrixX3d flatSurfaceNormals(const FlatMesh& flat, const Eigen::MatrixX3d& meshNormals)
{
  Eigen::MatrixX3d normals(flat.plane.vertexCount(), 3);
  for (int v = 0; v < flat.plane.vertexCount(); ++v)
  {
    const auto [a, b] = flat.surfaceEdge[v];
    const double w = flat.surfaceWeight[v];
    normals.row(v) = ((1.0 - w) * meshNormals.row(a) + w * meshNormals.row(b)).normalized();
  }
  return normals;
}

Eigen::MatrixX3d centrelineViewNormals(const FlatMesh& flat, const Eigen::MatrixX3d& surfaceNormals,
                                       const Centreline& centreline)
{
  const int n = flat.plane.vertexCount();
  Eigen::MatrixX3d normals(n, 3);
  for (int v = 0; v < n; ++v)
  {
    const Eigen::Vector3d x = flat.surface.row(v).transpose();
    const Eigen::Vector3d eye = centreline.at(flat.plane.V(v, 1));
    Eigen::Vector3d view = eye - x;
    const double distance = view.norm();
    // Facing the lumen: the outward normal turned around.
    const Eigen::Vector3d facing = -surfaceNormals.row(v).transpose();
    const double cosine = distance > 0.0 ? std::clamp(facing.dot(view / distance), -1.0, 1.0) : 1.0;
    const double sine = std::sqrt(std::max(0.0, 1.0 - cosine * cosine));
    normals.row(v) << sine, 0.0, cosine;
  }
  return normals;
}

} // namespace tubular
