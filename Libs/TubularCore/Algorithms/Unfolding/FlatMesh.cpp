#include "Unfolding/FlatMesh.h"

#include "Core/Errors.h"
#include "Mesh/MeshConnectivity.h"
#include "Mesh/MeshGeometry.h"
#include "Mesh/PathInsertion.h"
#include "Mesh/SurfacePoint.h"

#include <algorithm>
#include <cmath>
#include <map>

namespace tubular
{

namespace
{

// A node of the angle-0 line: an input vertex at angle 0, or a crossing inside an edge.
struct CutNode
{
  SurfacePoint point;
  std::vector<int> neighbours;
};

// Relative tolerance below which an angle counts as 0 (mod 2*pi).
constexpr double kOnCut = 1e-10;

bool onCut(double angle)
{
  return angle < kOnCut || kTwoPi - angle < kOnCut;
}

} // namespace

double millimetreScale(const TriangleMesh& mesh, const CylindricalMap& map)
{
  return std::sqrt(surfaceArea(mesh) / (kTwoPi * map.length));
}

FlatMesh unfoldToRectangle(const TriangleMesh& mesh, const CylindricalMap& map)
{
  const int n = mesh.vertexCount();
  const MeshConnectivity c = buildConnectivity(mesh);

  // Nodes: vertices at angle 0, then crossings inside edges.
  std::vector<CutNode> nodes;
  std::vector<int> vertexNode(n, -1), edgeNode(c.edgeCount(), -1);
  for (int v = 0; v < n; ++v)
  {
    if (onCut(map.uv(v, 0)))
    {
      vertexNode[v] = static_cast<int>(nodes.size());
      nodes.push_back({SurfacePoint::atVertex(v), {}});
    }
  }
  for (int e = 0; e < c.edgeCount(); ++e)
  {
    const int a = c.edges[e][0], b = c.edges[e][1];
    if (vertexNode[a] >= 0 || vertexNode[b] >= 0)
    {
      continue;
    }
    const double ua = map.uv(a, 0);
    const double delta = std::remainder(map.uv(b, 0) - ua, kTwoPi);
    const double end = ua + delta;
    double t = -1.0;
    if (end >= kTwoPi)
    {
      t = (kTwoPi - ua) / delta;
    }
    else if (end < 0.0)
    {
      t = -ua / delta;
    }
    if (t > 0.0 && t < 1.0)
    {
      edgeNode[e] = static_cast<int>(nodes.size());
      nodes.push_back({SurfacePoint::onEdge(e, t), {}});
    }
  }

  // Each face the line crosses joins two of its nodes.
  const auto link = [&](int p, int q)
  {
    if (std::find(nodes[p].neighbours.begin(), nodes[p].neighbours.end(), q) ==
        nodes[p].neighbours.end())
    {
      nodes[p].neighbours.push_back(q);
      nodes[q].neighbours.push_back(p);
    }
  };
  for (int f = 0; f < mesh.faceCount(); ++f)
  {
    std::vector<int> onFace;
    for (int k = 0; k < 3; ++k)
    {
      if (vertexNode[mesh.F(f, k)] >= 0)
      {
        onFace.push_back(vertexNode[mesh.F(f, k)]);
      }
      if (edgeNode[c.faceEdges[f][k]] >= 0)
      {
        onFace.push_back(edgeNode[c.faceEdges[f][k]]);
      }
    }
    if (onFace.size() == 2)
    {
      // Two vertices of the face on the line: the line runs along their edge, unless the face
      // merely touches it from one side (then the third corner decides nothing: keep the edge).
      link(onFace[0], onFace[1]);
    }
    else if (onFace.size() > 2)
    {
      throw InvalidInputError(
          "face " + std::to_string(f) +
          " has all its corners on the angle-0 line; the map is degenerate there");
    }
  }

  // Walk the line from the first end to the second.
  const auto atEnd = [&](const CutNode& node, bool second)
  {
    if (node.point.isVertex())
    {
      const double axial = map.uv(node.point.vertex, 1);
      const bool isBoundary =
          std::any_of(c.vertexEdges.begin() + c.vertexEdgeOffsets[node.point.vertex],
                      c.vertexEdges.begin() + c.vertexEdgeOffsets[node.point.vertex + 1],
                      [&](int e) { return c.isBoundaryEdge(e); });
      return isBoundary && (second ? axial > 0.5 * map.length : axial < 0.5 * map.length);
    }
    const int e = node.point.edge;
    const double axial =
        (1.0 - node.point.t) * map.uv(c.edges[e][0], 1) + node.point.t * map.uv(c.edges[e][1], 1);
    return c.isBoundaryEdge(e) && (second ? axial > 0.5 * map.length : axial < 0.5 * map.length);
  };
  int start = -1;
  for (size_t i = 0; i < nodes.size(); ++i)
  {
    if (atEnd(nodes[i], false))
    {
      if (start >= 0)
      {
        throw InvalidInputError("the angle-0 line meets the first end twice; the map folds");
      }
      start = static_cast<int>(i);
    }
  }
  if (start < 0)
  {
    throw InvalidInputError("the angle-0 line does not start on the first end");
  }
  std::vector<SurfacePoint> path;
  std::vector<char> visited(nodes.size(), 0);
  for (int current = start, previous = -1; current >= 0;)
  {
    visited[current] = 1;
    path.push_back(nodes[current].point);
    int next = -1;
    for (int candidate : nodes[current].neighbours)
    {
      if (candidate != previous && !visited[candidate])
      {
        next = candidate;
      }
    }
    previous = current;
    current = next;
  }
  const bool complete = std::all_of(visited.begin(), visited.end(), [](char v) { return v != 0; });
  if (!complete || !atEnd(CutNode{path.back(), {}}, true))
  {
    throw InvalidInputError("the angle-0 line is not one curve from end to end; the map folds");
  }

  const PathInsertion cut = insertPath(mesh, c, path);
  const TriangleMesh& refined = cut.mesh;
  const int refinedCount = refined.vertexCount();

  // Parameter coordinates of the refined vertices: inserted points lie at angle 0.
  ParameterCoordinates uv(refinedCount, 2);
  uv.topRows(n) = map.uv;
  for (size_t i = 0; i < cut.newVertexSource.size(); ++i)
  {
    const SurfacePoint& p = cut.newVertexSource[i];
    const int a = c.edges[p.edge][0], b = c.edges[p.edge][1];
    uv(n + static_cast<int>(i), 0) = 0.0;
    uv(n + static_cast<int>(i), 1) = (1.0 - p.t) * map.uv(a, 1) + p.t * map.uv(b, 1);
  }
  std::vector<char> onPath(refinedCount, 0);
  for (int v : cut.path)
  {
    onPath[v] = 1;
    uv(v, 0) = 0.0;
  }

  // The flat mesh: the cut's vertices get a second copy at angle 2*pi, used by the faces on
  // the side where the angle approaches 2*pi.
  FlatMesh flat;
  flat.length = map.length;
  std::vector<int> duplicate(refinedCount, -1);
  int count = refinedCount;
  for (int v : cut.path)
  {
    duplicate[v] = count++;
  }
  flat.plane.V = Vertices::Zero(count, 3);
  flat.surface.resize(count, 3);
  flat.surfaceVertex.assign(count, -1);
  flat.surfaceEdge.assign(count, {-1, -1});
  flat.surfaceWeight.assign(count, 0.0);
  for (int v = 0; v < refinedCount; ++v)
  {
    const int copies[2] = {v, duplicate[v]};
    for (int copy : copies)
    {
      if (copy < 0)
      {
        continue;
      }
      flat.plane.V(copy, 0) = copy == v ? uv(v, 0) : kTwoPi;
      flat.plane.V(copy, 1) = uv(v, 1);
      flat.surface.row(copy) = refined.V.row(v);
      flat.surfaceVertex[copy] = v < n ? v : -1;
      if (v < n)
      {
        flat.surfaceEdge[copy] = {v, v};
      }
      else
      {
        const SurfacePoint& p = cut.newVertexSource[v - n];
        flat.surfaceEdge[copy] = {c.edges[p.edge][0], c.edges[p.edge][1]};
        flat.surfaceWeight[copy] = p.t;
      }
    }
  }
  flat.plane.F = refined.F;
  flat.sourceFace = cut.sourceFace;
  for (int f = 0; f < refined.faceCount(); ++f)
  {
    bool touches = false, highSide = false;
    for (int k = 0; k < 3; ++k)
    {
      const int v = refined.F(f, k);
      touches = touches || onPath[v];
      highSide = highSide || (!onPath[v] && uv(v, 0) > M_PI);
    }
    if (touches && highSide)
    {
      for (int k = 0; k < 3; ++k)
      {
        const int v = refined.F(f, k);
        if (onPath[v])
        {
          flat.plane.F(f, k) = duplicate[v];
        }
      }
    }
  }
  return flat;
}

} // namespace tubular
