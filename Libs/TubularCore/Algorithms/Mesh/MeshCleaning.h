#pragma once

#include "Mesh/TriangleMesh.h"

#include <vector>

namespace tubular
{

/// A mesh derived from another one, with the index of each of its vertices in the source.
struct DerivedMesh
{
  TriangleMesh mesh;
  /// #V of `mesh`: index of each vertex in the source mesh.
  std::vector<int> sourceVertex;
  /// #F of `mesh`: index of each face in the source mesh.
  std::vector<int> sourceFace;
};

/// Merges vertices with bit-identical coordinates (STL files store each triangle's corners
/// separately). Faces that lose a corner by the merge (zero-length edges) are dropped.
DerivedMesh mergeDuplicateVertices(const TriangleMesh& mesh);

/// Drops vertices no face refers to and renumbers the faces.
DerivedMesh removeUnusedVertices(const TriangleMesh& mesh);

/// The faces with keep[f] != 0, with unused vertices removed.
DerivedMesh extractFaces(const TriangleMesh& mesh, const std::vector<char>& keep);

/// Reverses the winding of every face.
TriangleMesh reversedWinding(const TriangleMesh& mesh);

} // namespace tubular
