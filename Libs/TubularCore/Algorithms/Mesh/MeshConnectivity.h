#pragma once

#include "Mesh/TriangleMesh.h"

#include <array>
#include <vector>

namespace tubular
{

/// Edge and incidence tables of a triangle mesh, built once and shared by the algorithms.
///
/// Edge e joins edges[e][0] < edges[e][1]. faceEdges[f][k] is the edge between corners k and
/// k+1 (mod 3) of face f; the corner opposite to it is k+2 (mod 3). An edge stores up to two
/// incident faces in edgeFaces (-1 where absent); edgeFaceCount holds the true count, which
/// exceeds 2 at non-manifold edges.
struct MeshConnectivity
{
  std::vector<std::array<int, 2>> edges;
  std::vector<std::array<int, 2>> edgeFaces;
  std::vector<int> edgeFaceCount;
  std::vector<std::array<int, 3>> faceEdges;
  /// Faces around vertex v: vertexFaces[vertexFaceOffsets[v] .. vertexFaceOffsets[v+1]).
  std::vector<int> vertexFaceOffsets;
  std::vector<int> vertexFaces;
  /// Edges at vertex v: vertexEdges[vertexEdgeOffsets[v] .. vertexEdgeOffsets[v+1]).
  std::vector<int> vertexEdgeOffsets;
  std::vector<int> vertexEdges;

  int edgeCount() const { return static_cast<int>(edges.size()); }
  bool isBoundaryEdge(int e) const { return edgeFaceCount[e] == 1; }
  int otherVertex(int e, int v) const { return edges[e][0] == v ? edges[e][1] : edges[e][0]; }
  /// The face across edge e from face f, or -1 on a boundary (or non-manifold) edge.
  int otherFace(int e, int f) const
  {
    if (edgeFaceCount[e] != 2)
    {
      return -1;
    }
    return edgeFaces[e][0] == f ? edgeFaces[e][1] : edgeFaces[e][0];
  }
  /// The edge joining a and b, or -1.
  int findEdge(int a, int b) const;
};

/// Builds the tables. Requires indices in [0, #V); faces with repeated indices are kept and
/// contribute the edges they have.
MeshConnectivity buildConnectivity(const TriangleMesh& mesh);

/// Corner index (0..2) of vertex v in face f, or -1.
int cornerOf(const Faces& F, int f, int v);

/// Rotates around vertex v: the face that follows f counter-clockwise (seen from outside), i.e.
/// across the edge from v to the last corner of f (in the order v, a, b). -1 at a boundary.
int nextFaceAroundVertex(const TriangleMesh& mesh, const MeshConnectivity& c, int f, int v);
/// The face that precedes f counter-clockwise around v (across the edge from v to a). -1 at a
/// boundary.
int previousFaceAroundVertex(const TriangleMesh& mesh, const MeshConnectivity& c, int f, int v);

/// The face in which the directed edge a -> b appears (in corner order), or -1.
int faceWithDirectedEdge(const TriangleMesh& mesh, const MeshConnectivity& c, int a, int b);

/// The connected component (through faces) of each vertex, numbered 0, 1, ... in the order of
/// their first vertex; -1 for a vertex no face uses.
std::vector<int> vertexComponents(const TriangleMesh& mesh);

} // namespace tubular
