#pragma once

#include "Core/Progress.h"
#include "Mesh/TriangleMesh.h"
#include "Mesh/TubeOrientation.h"

#include <vector>

namespace tubular
{

/// One vertex split of a progressive mesh: the inverse of a half-edge collapse of `vertex`
/// into `parent` (§2.5.2). Applying it revives up to two faces and gives back to `vertex` the
/// corners of the faces listed in ProgressiveMesh::movedFaces[movedBegin, movedEnd) that
/// `parent` took over.
struct VertexSplit
{
  int vertex = -1;
  int parent = -1;
  int revivedFaces[2] = {-1, -1};
  int movedBegin = 0;
  int movedEnd = 0;
};

/// A tube simplified by half-edge collapses down to its base mesh, with the splits that
/// rebuild it. Every level's vertices are input vertices (no new positions are made).
struct ProgressiveMesh
{
  /// Connectivity of the base mesh: baseFaces rows of the faces with baseFaceAlive != 0.
  /// Rows of the other faces are their connectivity when they were removed; the splits bring
  /// them back.
  Faces baseFaces;
  std::vector<char> baseFaceAlive;
  std::vector<int> baseVertices;
  /// In the order to apply them (coarse to fine), the reverse of the collapse order.
  std::vector<VertexSplit> splits;
  std::vector<int> movedFaces;
  /// How many collapses the error-ordered pass could not make, so that they were taken in any
  /// legal order instead.
  int unorderedCollapses = 0;
};

/// Builds the progressive mesh of a prepared tube by half-edge collapses ordered by quadric
/// error, each subject to the four conditions of §2.5.2: no non-manifold result, no degenerate
/// (or folded) triangle, no triangle with its three corners on one boundary, and boundary
/// vertices collapse only along their boundary into a vertex of the same boundary (which keeps
/// at least three). It ends at six vertices, three on each end. Throws TopologyError when no
/// legal collapse is left above six vertices (the surface is not a valid tube).
ProgressiveMesh buildProgressiveMesh(const TriangleMesh& mesh, const TubeEnds& ends,
                                     const ProgressCallback& progress = {});

} // namespace tubular
