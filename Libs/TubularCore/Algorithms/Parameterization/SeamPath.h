#pragma once

#include "Mesh/MeshConnectivity.h"
#include "Mesh/TriangleMesh.h"
#include "Mesh/TubeOrientation.h"

#include <vector>

namespace tubular
{

/// A vertex path from the first end of a tube to the second, along which the periodic angle
/// jumps by 2*pi, and the jump as seen from each face corner (§2.4.1).
struct Seam
{
  /// Vertex ids from a vertex of the first end to a vertex of the second end; only the two
  /// extremities lie on a boundary.
  std::vector<int> path;
  /// #F by 3, 0 or 1: inside face f the angle at corner k is u[F(f,k)] + 2*pi*periods(f,k).
  /// Faces on the left of the path (walking from the first end, outward normals up) see the
  /// path vertices one period higher; with right-handed (angle, axial, normal) frames the left
  /// side is where the angle approaches 2*pi.
  Faces periods;
};

/// The shortest edge path between the ends (Dijkstra on edge lengths), from `startVertex`
/// when it is >= 0 (it must lie on the first end), else from any vertex of the first end.
/// Requires outward-oriented faces. Throws TopologyError when the ends are not connected.
Seam shortestSeam(const TriangleMesh& mesh, const MeshConnectivity& connectivity,
                  const TubeEnds& ends, int startVertex = -1);

/// The seam along a given vertex path (first vertex on the first end, last on the second end,
/// no other boundary vertex, consecutive vertices joined by edges). Throws InvalidInputError
/// for a path that breaks these rules or crosses itself.
Seam seamAlongPath(const TriangleMesh& mesh, const MeshConnectivity& connectivity,
                   const TubeEnds& ends, const std::vector<int>& path);

} // namespace tubular
