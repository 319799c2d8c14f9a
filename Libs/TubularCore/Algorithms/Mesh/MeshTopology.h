#pragma once

#include "Mesh/MeshConnectivity.h"
#include "Mesh/TriangleMesh.h"

#include <string>
#include <vector>

namespace tubular
{

/// What a surface is made of, as a person checking a segmentation would want to know it.
struct TopologyReport
{
  int vertexCount = 0;
  int edgeCount = 0;
  int faceCount = 0;
  /// Vertices referenced by no face (they are ignored by every count below).
  int unusedVertexCount = 0;
  /// Vertices with a NaN or infinite coordinate.
  int nonFiniteVertexCount = 0;
  int componentCount = 0;
  /// Number of edges of each boundary loop, largest first.
  std::vector<int> boundaryLoopSizes;
  /// V - E + F over the used vertices.
  int eulerCharacteristic = 0;
  /// Genus of a connected, orientable, manifold surface; -1 when it is not defined.
  int genus = -1;
  int nonManifoldEdgeCount = 0;
  int nonManifoldVertexCount = 0;
  /// Interior edges whose two faces traverse them in the same direction.
  int inconsistentlyOrientedEdgeCount = 0;
  bool orientable = true;
  /// Faces with a repeated vertex or (numerically) zero area.
  int degenerateFaceCount = 0;
  /// The first few offending elements, for messages: face ids, edge vertex pairs, vertex ids.
  std::vector<int> degenerateFaces;
  std::vector<std::array<int, 2>> nonManifoldEdges;
  std::vector<int> nonManifoldVertices;

  bool isClosed() const { return boundaryLoopSizes.empty(); }
  /// One manifold, orientable surface without degenerate faces (any genus and boundaries).
  bool isCleanManifold() const
  {
    return faceCount > 0 && nonFiniteVertexCount == 0 && componentCount == 1 &&
           nonManifoldEdgeCount == 0 && nonManifoldVertexCount == 0 && orientable &&
           degenerateFaceCount == 0;
  }
  /// Multi-line human-readable summary.
  std::string toString() const;
};

/// Computes the report. Throws InvalidInputError when a face index is out of range.
TopologyReport analyzeTopology(const TriangleMesh& mesh);
TopologyReport analyzeTopology(const TriangleMesh& mesh, const MeshConnectivity& connectivity);

/// The boundary loops as closed vertex sequences (first vertex not repeated at the end). Each
/// loop follows the direction of the boundary edges in their faces when that is consistent.
std::vector<std::vector<int>> boundaryLoops(const TriangleMesh& mesh,
                                            const MeshConnectivity& connectivity);

/// The problems that keep `report` from describing a tube (one orientable manifold, two
/// boundary loops, genus 0), as short phrases such as "3 boundary loops (113, 72, 66 edges); a
/// tube has exactly 2". Empty when the surface is a valid tube.
std::vector<std::string> tubeProblems(const TopologyReport& report);

/// Throws TopologyError (or InvalidInputError for malformed data) naming every problem found
/// by tubeProblems(); returns the report otherwise.
TopologyReport validateTube(const TriangleMesh& mesh);

/// Relative area below which a triangle counts as degenerate: |cross| <= eps * (longest edge)^2.
constexpr double kDegenerateFaceTolerance = 1e-12;

} // namespace tubular
