#pragma once

namespace tubular
{

/// A point on a mesh that lies on a vertex or on an edge.
struct SurfacePoint
{
  /// The vertex, or -1 for a point on an edge.
  int vertex = -1;
  /// For a point on an edge: the edge id (MeshConnectivity) and the position
  /// (1 - t) * edges[edge][0] + t * edges[edge][1], with 0 < t < 1.
  int edge = -1;
  double t = 0.0;

  static SurfacePoint atVertex(int v) { return {v, -1, 0.0}; }
  static SurfacePoint onEdge(int e, double t) { return {-1, e, t}; }
  bool isVertex() const { return vertex >= 0; }
};

} // namespace tubular
