#pragma once

#include "Mesh/TriangleMesh.h"

#include <Eigen/Core>

#include <vector>

namespace tubular
{

/// #F areas of the faces.
Eigen::VectorXd faceAreas(const TriangleMesh& mesh);

/// Total surface area.
double surfaceArea(const TriangleMesh& mesh);

/// Length of the bounding-box diagonal (0 for an empty mesh).
double boundingBoxDiagonal(const TriangleMesh& mesh);

/// Mean edge length over the three edges of every face.
double meanEdgeLength(const TriangleMesh& mesh);

/// Area-weighted centroid and principal axes of the surface. axes.col(0) is the direction of
/// largest spread; the columns form a right-handed orthonormal frame.
struct PrincipalAxes
{
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();
  Eigen::Vector3d variances = Eigen::Vector3d::Zero();
};
PrincipalAxes principalAxes(const TriangleMesh& mesh);

/// Volume enclosed by the surface after closing each boundary loop with a fan of triangles
/// around the loop's centroid. Positive when the faces are oriented with outward normals.
double cappedSignedVolume(const TriangleMesh& mesh, const std::vector<std::vector<int>>& loops);

/// Length-weighted centroid of a closed vertex loop.
Eigen::Vector3d loopCentroid(const TriangleMesh& mesh, const std::vector<int>& loop);

/// Total length of a closed vertex loop.
double loopLength(const TriangleMesh& mesh, const std::vector<int>& loop);

} // namespace tubular
