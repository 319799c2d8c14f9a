#pragma once

#include <Eigen/Core>

namespace tubular
{

/// #V by 3 vertex positions, one row per vertex (millimetres, RAS in the scene).
using Vertices = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
/// #F by 3 vertex indices, one row per triangle, counter-clockwise seen from outside.
using Faces = Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>;
/// #V by 2 parameter coordinates, one row per vertex.
using ParameterCoordinates = Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::RowMajor>;

/// The one mesh type of the algorithms: a triangle soup with shared vertices.
struct TriangleMesh
{
  Vertices V;
  Faces F;

  int vertexCount() const { return static_cast<int>(V.rows()); }
  int faceCount() const { return static_cast<int>(F.rows()); }
};

} // namespace tubular
