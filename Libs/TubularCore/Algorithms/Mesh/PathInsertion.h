#pragma once

#include "Mesh/MeshConnectivity.h"
#include "Mesh/SurfacePoint.h"
#include "Mesh/TriangleMesh.h"

#include <vector>

namespace tubular
{

/// A mesh refined so that a polyline over its faces runs along its edges.
struct PathInsertion
{
  /// The refined mesh: the input vertices keep their ids; new vertices follow them.
  TriangleMesh mesh;
  /// The polyline as vertex ids of the refined mesh (repeated points removed).
  std::vector<int> path;
  /// For each new vertex (id - input vertex count): the input edge it lies on.
  std::vector<SurfacePoint> newVertexSource;
  /// #F of the refined mesh: the input face each face comes from.
  std::vector<int> sourceFace;
};

/// Inserts a polyline into the mesh, splitting the faces it crosses without moving any vertex,
/// so no area is lost or counted twice. Consecutive points must share a face; each edge may be
/// crossed at most once. Faces keep their orientation. Throws InvalidInputError when the
/// points break these rules.
PathInsertion insertPath(const TriangleMesh& mesh, const MeshConnectivity& connectivity,
                         const std::vector<SurfacePoint>& points);

} // namespace tubular
