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

bool FlatStrip::holds(const Eigen::Vector2d& layout, double tolerance) const
{
  const Eigen::Vector2d low = offset, high = offset + scale * Eigen::Vector2d(kTwoPi, to - from);
  return layout.x() >= low.x() - tolerance && layout.x() <= high.x() + tolerance &&
         layout.y() >= low.y() - tolerance && layout.y() <= high.y() + tolerance;
}

std::array<Eigen::Vector2d, 2> FlatMesh::extent() const
{
  if (strips.empty())
  {
    return {Eigen::Vector2d::Zero(), Eigen::Vector2d(kTwoPi, length)};
  }
  Eigen::Vector2d low = strips.front().offset, high = low;
  for (const FlatStrip& strip : strips)
  {
    low = low.cwiseMin(strip.offset);
    high =
        high.cwiseMax(strip.offset + strip.scale * Eigen::Vector2d(kTwoPi, strip.to - strip.from));
  }
  return {low, high};
}

FlatMesh layOutStrips(const std::vector<const FlatMesh*>& pieces, const std::vector<int>& segments,
                      const std::vector<double>& scales, double gap)
{
  if (pieces.empty() || segments.size() != pieces.size() || scales.size() != pieces.size())
  {
    throw InvalidInputError("strips to lay out need one segment number and scale per piece");
  }
  FlatMesh joined;
  int vertices = 0, faces = 0;
  for (const FlatMesh* piece : pieces)
  {
    vertices += piece->plane.vertexCount();
    faces += piece->plane.faceCount();
  }
  joined.plane.V.resize(vertices, 3);
  joined.plane.F.resize(faces, 3);
  joined.surface.resize(vertices, 3);
  joined.local.resize(vertices, 2);
  joined.surfaceVertex.reserve(vertices);
  joined.surfaceEdge.reserve(vertices);
  joined.surfaceWeight.reserve(vertices);
  joined.sourceFace.reserve(faces);
  joined.faceStrip.reserve(faces);
  double left = 0.0;
  int v0 = 0, f0 = 0;
  for (size_t i = 0; i < pieces.size(); ++i)
  {
    const FlatMesh& piece = *pieces[i];
    if (!piece.strips.empty() || piece.plane.vertexCount() == 0 || !(scales[i] > 0.0))
    {
      throw InvalidInputError("a strip to lay out must be one non-empty rectangle with a "
                              "positive scale");
    }
    FlatStrip strip;
    strip.segment = segments[i];
    strip.scale = scales[i];
    strip.length = piece.length;
    strip.from = piece.plane.V.col(1).minCoeff();
    strip.to = piece.plane.V.col(1).maxCoeff();
    strip.offset = {left, 0.0};
    left += strip.scale * kTwoPi + gap;
    const int n = piece.plane.vertexCount();
    for (int v = 0; v < n; ++v)
    {
      const Eigen::Vector2d local(piece.plane.V(v, 0), piece.plane.V(v, 1));
      const Eigen::Vector2d placed = strip.place(local);
      joined.plane.V.row(v0 + v) << placed.x(), placed.y(), 0.0;
      joined.local.row(v0 + v) = local.transpose();
    }
    joined.surface.middleRows(v0, n) = piece.surface;
    joined.surfaceVertex.insert(joined.surfaceVertex.end(), piece.surfaceVertex.begin(),
                                piece.surfaceVertex.end());
    joined.surfaceEdge.insert(joined.surfaceEdge.end(), piece.surfaceEdge.begin(),
                              piece.surfaceEdge.end());
    joined.surfaceWeight.insert(joined.surfaceWeight.end(), piece.surfaceWeight.begin(),
                                piece.surfaceWeight.end());
    const int m = piece.plane.faceCount();
    joined.plane.F.middleRows(f0, m) = piece.plane.F.array() + v0;
    joined.sourceFace.insert(joined.sourceFace.end(), piece.sourceFace.begin(),
                             piece.sourceFace.end());
    joined.faceStrip.insert(joined.faceStrip.end(), m, static_cast<int>(i));
    joined.strips.push_back(strip);
    v0 += n;
    f0 += m;
  }
  const auto box = joined.extent();
  joined.length = box[1].y() - box[0].y();
  return joined;
}

void turnFlatMesh(FlatMesh& flat)
{
  if (!flat.strips.empty())
  {
    throw InvalidInputError("only a single rectangle can be turned");
  }
  flat.plane.V.col(0) = (kTwoPi - flat.plane.V.col(0).array()).matrix();
  flat.plane.V.col(1) = (flat.length - flat.plane.V.col(1).array()).matrix();
}

Eigen::MatrixX3d FlatClip::carry(const Eigen::MatrixX3d& perVertex, bool unit) const
{
  Eigen::MatrixX3d out(static_cast<Eigen::Index>(from.size()), 3);
  for (size_t v = 0; v < from.size(); ++v)
  {
    Eigen::Vector3d row = (1.0 - weight[v]) * perVertex.row(from[v][0]).transpose() +
                          weight[v] * perVertex.row(from[v][1]).transpose();
    if (unit && row.norm() > 0.0)
    {
      row.normalize();
    }
    out.row(static_cast<Eigen::Index>(v)) = row.transpose();
  }
  return out;
}

FlatClip clipFlatMesh(const FlatMesh& flat, double from, double to)
{
  if (!flat.strips.empty() || !(to > from))
  {
    throw InvalidInputError("only a single rectangle is clipped, between two increasing levels");
  }
  FlatClip clip;
  std::vector<int> copied(flat.plane.vertexCount(), -1);
  // Points on an edge at one of the two levels, by (lower vertex, higher vertex, level).
  std::map<std::array<int, 3>, int> crossings;
  std::vector<Eigen::Vector2d> planar;
  const auto copyOf = [&](int v)
  {
    if (copied[v] < 0)
    {
      copied[v] = static_cast<int>(clip.from.size());
      clip.from.push_back({v, v});
      clip.weight.push_back(0.0);
      planar.emplace_back(flat.plane.V(v, 0), flat.plane.V(v, 1));
    }
    return copied[v];
  };
  const auto crossing = [&](int a, int b, int level)
  {
    const std::array<int, 3> key = {std::min(a, b), std::max(a, b), level};
    auto found = crossings.find(key);
    if (found != crossings.end())
    {
      return found->second;
    }
    const double y = level == 0 ? from : to;
    const int p = key[0], q = key[1];
    const double t = (y - flat.plane.V(p, 1)) / (flat.plane.V(q, 1) - flat.plane.V(p, 1));
    if (!(t > 1e-12) || !(t < 1.0 - 1e-12)) // at a vertex: that vertex
    {
      const int at = copyOf(t < 0.5 ? p : q);
      crossings.emplace(key, at);
      return at;
    }
    const int id = static_cast<int>(clip.from.size());
    clip.from.push_back({p, q});
    clip.weight.push_back(t);
    planar.emplace_back((1.0 - t) * flat.plane.V(p, 0) + t * flat.plane.V(q, 0), y);
    crossings.emplace(key, id);
    return id;
  };
  // A polygon vertex: an input vertex, or a crossing of the edge (a, b) at a level.
  struct Corner
  {
    int a, b, level; // level -1: the input vertex a
    double y;
  };
  std::vector<std::array<int, 3>> faces;
  std::vector<int> sourceFace;
  for (int f = 0; f < flat.plane.faceCount(); ++f)
  {
    std::vector<Corner> polygon;
    for (int k = 0; k < 3; ++k)
    {
      const int v = flat.plane.F(f, k);
      polygon.push_back({v, v, -1, flat.plane.V(v, 1)});
    }
    // Clip against y >= from, then y <= to (Sutherland-Hodgman); a crossing is made only on
    // an input edge, since the first clip's crossings lie on the first level.
    for (int level = 0; level < 2; ++level)
    {
      const auto inside = [&](const Corner& c) { return level == 0 ? c.y >= from : c.y <= to; };
      std::vector<Corner> out;
      for (size_t i = 0; i < polygon.size(); ++i)
      {
        const Corner& p = polygon[i];
        const Corner& q = polygon[(i + 1) % polygon.size()];
        if (inside(p))
        {
          out.push_back(p);
        }
        if (inside(p) != inside(q))
        {
          // A crossed side lies on an input edge: between two input vertices, or from a
          // crossing of the first level along that crossing's edge (the first level's own
          // side, between two of its crossings, never reaches the second level).
          const bool vertices = p.level < 0 && q.level < 0;
          const int ea = vertices ? p.a : (p.level >= 0 ? p.a : q.a);
          const int eb = vertices ? q.a : (p.level >= 0 ? p.b : q.b);
          out.push_back({ea, eb, level, level == 0 ? from : to});
        }
      }
      polygon = std::move(out);
      if (polygon.size() < 3)
      {
        break;
      }
    }
    if (polygon.size() < 3)
    {
      continue;
    }
    std::vector<int> ids;
    for (const Corner& c : polygon)
    {
      ids.push_back(c.level < 0 ? copyOf(c.a) : crossing(c.a, c.b, c.level));
    }
    for (size_t i = 1; i + 1 < ids.size(); ++i)
    {
      if (ids[0] != ids[i] && ids[i] != ids[i + 1] && ids[0] != ids[i + 1])
      {
        faces.push_back({ids[0], ids[i], ids[i + 1]});
        sourceFace.push_back(flat.sourceFace.empty() ? f : flat.sourceFace[f]);
      }
    }
  }
  FlatMesh& part = clip.flat;
  const int n = static_cast<int>(clip.from.size());
  part.length = flat.length;
  part.plane.V = Vertices::Zero(n, 3);
  part.surface.resize(n, 3);
  part.surfaceVertex.assign(n, -1);
  part.surfaceEdge.assign(n, {-1, -1});
  part.surfaceWeight.assign(n, 0.0);
  for (int v = 0; v < n; ++v)
  {
    const auto [p, q] = clip.from[v];
    const double t = clip.weight[v];
    part.plane.V(v, 0) = planar[v].x();
    part.plane.V(v, 1) = planar[v].y();
    part.surface.row(v) = (1.0 - t) * flat.surface.row(p) + t * flat.surface.row(q);
    if (p == q)
    {
      part.surfaceVertex[v] = flat.surfaceVertex.empty() ? -1 : flat.surfaceVertex[p];
      if (!flat.surfaceEdge.empty())
      {
        part.surfaceEdge[v] = flat.surfaceEdge[p];
        part.surfaceWeight[v] = flat.surfaceWeight[p];
      }
    }
    else if (!flat.surfaceVertex.empty() && flat.surfaceVertex[p] >= 0 &&
             flat.surfaceVertex[q] >= 0)
    {
      // A point on the input edge between two copied vertices.
      part.surfaceEdge[v] = {flat.surfaceVertex[p], flat.surfaceVertex[q]};
      part.surfaceWeight[v] = t;
    }
    else if (!flat.surfaceEdge.empty())
    {
      // Between a copied vertex and a point of the angle-0 cut (or two such points): for
      // per-vertex data, the nearer of the two (the surface point itself is exact).
      const int nearer = t < 0.5 ? p : q;
      part.surfaceEdge[v] = flat.surfaceEdge[nearer];
      part.surfaceWeight[v] = flat.surfaceWeight[nearer];
    }
  }
  part.plane.F.resize(static_cast<Eigen::Index>(faces.size()), 3);
  for (size_t f = 0; f < faces.size(); ++f)
  {
    part.plane.F.row(static_cast<Eigen::Index>(f)) << faces[f][0], faces[f][1], faces[f][2];
  }
  part.sourceFace = std::move(sourceFace);
  return clip;
}

} // namespace tubular
