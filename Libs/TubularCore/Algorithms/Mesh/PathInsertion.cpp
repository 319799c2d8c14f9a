#include "Mesh/PathInsertion.h"

#include "Core/Errors.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <utility>

namespace tubular
{

namespace
{

using Segment = std::pair<int, int>; // unordered: first < second

Segment makeSegment(int a, int b)
{
  return {std::min(a, b), std::max(a, b)};
}

// Faces that contain the refined-mesh vertex `v` (an input vertex, or a point on an edge).
std::vector<int> facesOfPoint(const MeshConnectivity& c, int inputVertexCount,
                              const std::vector<SurfacePoint>& sources, int v)
{
  std::vector<int> faces;
  if (v < inputVertexCount)
  {
    faces.assign(c.vertexFaces.begin() + c.vertexFaceOffsets[v],
                 c.vertexFaces.begin() + c.vertexFaceOffsets[v + 1]);
  }
  else
  {
    const int e = sources[v - inputVertexCount].edge;
    for (int side = 0; side < std::min(2, c.edgeFaceCount[e]); ++side)
    {
      faces.push_back(c.edgeFaces[e][side]);
    }
  }
  std::sort(faces.begin(), faces.end());
  faces.erase(std::unique(faces.begin(), faces.end()), faces.end());
  return faces;
}

double minimumAngle(const Vertices& V, int a, int b, int c)
{
  const int corners[3] = {a, b, c};
  double smallest = M_PI;
  for (int k = 0; k < 3; ++k)
  {
    const Eigen::Vector3d o = V.row(corners[k]);
    const Eigen::Vector3d p = V.row(corners[(k + 1) % 3]).transpose() - o;
    const Eigen::Vector3d q = V.row(corners[(k + 2) % 3]).transpose() - o;
    smallest = std::min(smallest, std::atan2(p.cross(q).norm(), p.dot(q)));
  }
  return smallest;
}

} // namespace

PathInsertion insertPath(const TriangleMesh& mesh, const MeshConnectivity& c,
                         const std::vector<SurfacePoint>& points)
{
  const int n = mesh.vertexCount();
  PathInsertion result;
  std::map<int, int> vertexOnEdge; // input edge -> new vertex id
  std::vector<Eigen::Vector3d> newPositions;

  for (const SurfacePoint& p : points)
  {
    int id = p.vertex;
    if (!p.isVertex())
    {
      if (p.edge < 0 || p.edge >= c.edgeCount() || !(p.t > 0.0 && p.t < 1.0))
      {
        throw InvalidInputError("a path point lies on no valid edge position");
      }
      const auto found = vertexOnEdge.find(p.edge);
      if (found != vertexOnEdge.end())
      {
        const SurfacePoint& earlier = result.newVertexSource[found->second - n];
        if (std::abs(earlier.t - p.t) > 1e-12)
        {
          throw InvalidInputError("the path crosses edge " + std::to_string(c.edges[p.edge][0]) +
                                  "-" + std::to_string(c.edges[p.edge][1]) + " twice");
        }
        id = found->second;
      }
      else
      {
        id = n + static_cast<int>(result.newVertexSource.size());
        vertexOnEdge[p.edge] = id;
        result.newVertexSource.push_back(p);
        newPositions.push_back((1.0 - p.t) * mesh.V.row(c.edges[p.edge][0]).transpose() +
                               p.t * mesh.V.row(c.edges[p.edge][1]).transpose());
      }
    }
    if (result.path.empty() || result.path.back() != id)
    {
      result.path.push_back(id);
    }
  }

  result.mesh.V.resize(n + static_cast<Eigen::Index>(newPositions.size()), 3);
  result.mesh.V.topRows(n) = mesh.V;
  for (size_t i = 0; i < newPositions.size(); ++i)
  {
    result.mesh.V.row(n + static_cast<Eigen::Index>(i)) = newPositions[i].transpose();
  }

  // The segments each face must keep as edges.
  std::map<int, std::set<Segment>> constraints;
  for (size_t k = 0; k + 1 < result.path.size(); ++k)
  {
    const int a = result.path[k], b = result.path[k + 1];
    const auto fa = facesOfPoint(c, n, result.newVertexSource, a);
    const auto fb = facesOfPoint(c, n, result.newVertexSource, b);
    std::vector<int> common;
    std::set_intersection(fa.begin(), fa.end(), fb.begin(), fb.end(), std::back_inserter(common));
    if (common.empty())
    {
      throw InvalidInputError("consecutive path points " + std::to_string(k) + " and " +
                              std::to_string(k + 1) + " do not share a face");
    }
    if (a < n && b < n)
    {
      if (c.findEdge(a, b) < 0)
      {
        throw InvalidInputError("the path jumps between vertices " + std::to_string(a) + " and " +
                                std::to_string(b) + " that share no edge");
      }
      continue; // runs along an existing edge
    }
    for (int f : common)
    {
      constraints[f].insert(makeSegment(a, b));
    }
  }

  std::vector<std::array<int, 3>> faces;
  faces.reserve(mesh.faceCount() + 3 * vertexOnEdge.size());
  const auto emit = [&](int source, int a, int b, int cc)
  {
    faces.push_back({a, b, cc});
    result.sourceFace.push_back(source);
  };
  for (int f = 0; f < mesh.faceCount(); ++f)
  {
    const int p[3] = {mesh.F(f, 0), mesh.F(f, 1), mesh.F(f, 2)};
    int split[3]; // split[k]: new vertex on the edge from corner k to k+1, or -1
    int splitCount = 0;
    for (int k = 0; k < 3; ++k)
    {
      const auto found = vertexOnEdge.find(c.faceEdges[f][k]);
      split[k] = found == vertexOnEdge.end() ? -1 : found->second;
      splitCount += split[k] >= 0;
    }
    const std::set<Segment>& required = constraints[f];
    const auto allowed = [&](const std::vector<Segment>& edges)
    {
      return std::all_of(required.begin(), required.end(),
                         [&](const Segment& s)
                         { return std::find(edges.begin(), edges.end(), s) != edges.end(); });
    };
    if (splitCount == 0)
    {
      emit(f, p[0], p[1], p[2]);
    }
    else if (splitCount == 1)
    {
      const int k = split[0] >= 0 ? 0 : (split[1] >= 0 ? 1 : 2);
      const int s = split[k], a = p[k], b = p[(k + 1) % 3], o = p[(k + 2) % 3];
      if (!allowed({makeSegment(s, o), makeSegment(a, s), makeSegment(s, b)}))
      {
        throw InvalidInputError("the path cannot be inserted in face " + std::to_string(f));
      }
      emit(f, a, s, o);
      emit(f, s, b, o);
    }
    else if (splitCount == 2)
    {
      // Splits on edges k and k+1 share corner k+1.
      const int k = split[2] < 0 ? 0 : (split[0] < 0 ? 1 : 2);
      const int a = p[k], b = p[(k + 1) % 3], o = p[(k + 2) % 3];
      const int s = split[k], t = split[(k + 1) % 3];
      const std::vector<Segment> common = {makeSegment(s, t), makeSegment(a, s), makeSegment(s, b),
                                           makeSegment(b, t), makeSegment(t, o)};
      std::vector<Segment> optionA = common, optionB = common;
      optionA.push_back(makeSegment(a, t)); // quad (a, s, t, o) split by a-t
      optionB.push_back(makeSegment(s, o)); // quad split by s-o
      const bool canA = allowed(optionA), canB = allowed(optionB);
      if (!canA && !canB)
      {
        throw InvalidInputError("the path cannot be inserted in face " + std::to_string(f));
      }
      const Vertices& V = result.mesh.V;
      const double qualityA = std::min(minimumAngle(V, a, s, t), minimumAngle(V, a, t, o));
      const double qualityB = std::min(minimumAngle(V, a, s, o), minimumAngle(V, s, t, o));
      emit(f, s, b, t);
      if (canA && (!canB || qualityA >= qualityB))
      {
        emit(f, a, s, t);
        emit(f, a, t, o);
      }
      else
      {
        emit(f, a, s, o);
        emit(f, s, t, o);
      }
    }
    else
    {
      const std::vector<Segment> edges = {makeSegment(split[0], split[1]),
                                          makeSegment(split[1], split[2]),
                                          makeSegment(split[2], split[0])};
      std::vector<Segment> all = edges;
      for (int k = 0; k < 3; ++k)
      {
        all.push_back(makeSegment(p[k], split[k]));
        all.push_back(makeSegment(split[k], p[(k + 1) % 3]));
      }
      if (!allowed(all))
      {
        throw InvalidInputError("the path cannot be inserted in face " + std::to_string(f));
      }
      emit(f, p[0], split[0], split[2]);
      emit(f, split[0], p[1], split[1]);
      emit(f, split[2], split[1], p[2]);
      emit(f, split[0], split[1], split[2]);
    }
  }
  result.mesh.F.resize(static_cast<Eigen::Index>(faces.size()), 3);
  for (size_t i = 0; i < faces.size(); ++i)
  {
    result.mesh.F.row(static_cast<Eigen::Index>(i)) << faces[i][0], faces[i][1], faces[i][2];
  }
  return result;
}

} // namespace tubular
