#include "Mesh/MeshTopology.h"

#include "Core/Errors.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <functional>
#include <numeric>
#include <sstream>
#include <unordered_map>

namespace tubular
{

namespace
{

constexpr size_t kExampleLimit = 5;

class UnionFind
{
public:
  explicit UnionFind(int n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0); }
  int find(int x)
  {
    while (parent_[x] != x)
    {
      parent_[x] = parent_[parent_[x]];
      x = parent_[x];
    }
    return x;
  }
  void unite(int a, int b) { parent_[find(a)] = find(b); }

private:
  std::vector<int> parent_;
};

bool isDegenerateFace(const TriangleMesh& mesh, int f)
{
  const int a = mesh.F(f, 0), b = mesh.F(f, 1), c = mesh.F(f, 2);
  if (a == b || b == c || c == a)
  {
    return true;
  }
  const Eigen::Vector3d p = mesh.V.row(a), q = mesh.V.row(b), r = mesh.V.row(c);
  const double longest =
      std::max({(q - p).squaredNorm(), (r - q).squaredNorm(), (p - r).squaredNorm()});
  return (q - p).cross(r - p).norm() <= kDegenerateFaceTolerance * longest;
}

// Direction of edge e in face f: +1 when the face lists edges[e][0] -> edges[e][1].
int edgeDirectionInFace(const TriangleMesh& mesh, const MeshConnectivity& c, int e, int f)
{
  for (int k = 0; k < 3; ++k)
  {
    if (c.faceEdges[f][k] == e)
    {
      return mesh.F(f, k) == c.edges[e][0] ? 1 : -1;
    }
  }
  return 0;
}

std::string joinInts(const std::vector<int>& values)
{
  std::ostringstream out;
  for (size_t i = 0; i < values.size(); ++i)
  {
    out << (i ? ", " : "") << values[i];
  }
  return out.str();
}

} // namespace

TopologyReport analyzeTopology(const TriangleMesh& mesh)
{
  return analyzeTopology(mesh, buildConnectivity(mesh));
}

TopologyReport analyzeTopology(const TriangleMesh& mesh, const MeshConnectivity& c)
{
  TopologyReport r;
  const int n = mesh.vertexCount();
  const int m = mesh.faceCount();
  r.vertexCount = n;
  r.faceCount = m;
  r.edgeCount = c.edgeCount();

  std::vector<char> used(n, 0);
  for (int f = 0; f < m; ++f)
  {
    for (int k = 0; k < 3; ++k)
    {
      used[mesh.F(f, k)] = 1;
    }
  }
  int usedCount = 0;
  for (int v = 0; v < n; ++v)
  {
    usedCount += used[v];
    if (!mesh.V.row(v).allFinite())
    {
      ++r.nonFiniteVertexCount;
    }
  }
  r.unusedVertexCount = n - usedCount;
  r.eulerCharacteristic = usedCount - r.edgeCount + m;

  for (int f = 0; f < m; ++f)
  {
    if (isDegenerateFace(mesh, f))
    {
      if (r.degenerateFaces.size() < kExampleLimit)
      {
        r.degenerateFaces.push_back(f);
      }
      ++r.degenerateFaceCount;
    }
  }

  // Components through shared vertices.
  UnionFind components(n);
  for (int f = 0; f < m; ++f)
  {
    components.unite(mesh.F(f, 0), mesh.F(f, 1));
    components.unite(mesh.F(f, 1), mesh.F(f, 2));
  }
  std::vector<char> isRoot(n, 0);
  for (int v = 0; v < n; ++v)
  {
    if (used[v] && !isRoot[components.find(v)])
    {
      isRoot[components.find(v)] = 1;
      ++r.componentCount;
    }
  }

  for (int e = 0; e < c.edgeCount(); ++e)
  {
    if (c.edgeFaceCount[e] > 2)
    {
      if (r.nonManifoldEdges.size() < kExampleLimit)
      {
        r.nonManifoldEdges.push_back(c.edges[e]);
      }
      ++r.nonManifoldEdgeCount;
    }
    else if (c.edgeFaceCount[e] == 2 && edgeDirectionInFace(mesh, c, e, c.edgeFaces[e][0]) ==
                                            edgeDirectionInFace(mesh, c, e, c.edgeFaces[e][1]))
    {
      ++r.inconsistentlyOrientedEdgeCount;
    }
  }

  // A vertex is manifold when its faces form one fan, joined through manifold edges at it.
  // (A union-find over the vertex's faces, in one scratch buffer reused for every vertex.)
  std::vector<int> fan;
  const auto root = [&fan](int x)
  {
    while (fan[x] != x)
    {
      fan[x] = fan[fan[x]];
      x = fan[x];
    }
    return x;
  };
  for (int v = 0; v < n; ++v)
  {
    const int begin = c.vertexFaceOffsets[v];
    const int count = c.vertexFaceOffsets[v + 1] - begin;
    if (count == 0)
    {
      continue;
    }
    fan.resize(static_cast<size_t>(count));
    std::iota(fan.begin(), fan.end(), 0);
    bool nonManifold = false;
    for (int k = c.vertexEdgeOffsets[v]; k < c.vertexEdgeOffsets[v + 1]; ++k)
    {
      const int e = c.vertexEdges[k];
      if (c.edgeFaceCount[e] > 2)
      {
        nonManifold = true;
      }
      if (c.edgeFaceCount[e] != 2)
      {
        continue;
      }
      int ia = -1, ib = -1;
      for (int i = 0; i < count; ++i)
      {
        if (c.vertexFaces[begin + i] == c.edgeFaces[e][0])
        {
          ia = i;
        }
        if (c.vertexFaces[begin + i] == c.edgeFaces[e][1])
        {
          ib = i;
        }
      }
      if (ia >= 0 && ib >= 0)
      {
        fan[root(ia)] = root(ib);
      }
    }
    int fans = 0;
    for (int i = 0; i < count; ++i)
    {
      // A face listed twice (degenerate) is the same fan.
      const bool duplicate =
          std::find(c.vertexFaces.begin() + begin, c.vertexFaces.begin() + begin + i,
                    c.vertexFaces[begin + i]) != c.vertexFaces.begin() + begin + i;
      if (root(i) == i && !duplicate)
      {
        ++fans;
      }
    }
    if (fans > 1 || nonManifold)
    {
      if (r.nonManifoldVertices.size() < kExampleLimit)
      {
        r.nonManifoldVertices.push_back(v);
      }
      ++r.nonManifoldVertexCount;
    }
  }

  // Orientability: propagate a flip flag over manifold edges; a contradiction means the
  // surface cannot be oriented (a Moebius band, for example).
  std::vector<signed char> flip(m, -1);
  for (int seed = 0; seed < m && r.orientable; ++seed)
  {
    if (flip[seed] >= 0)
    {
      continue;
    }
    flip[seed] = 0;
    std::vector<int> stack = {seed};
    while (!stack.empty() && r.orientable)
    {
      const int f = stack.back();
      stack.pop_back();
      for (int k = 0; k < 3; ++k)
      {
        const int e = c.faceEdges[f][k];
        const int g = c.otherFace(e, f);
        if (g < 0)
        {
          continue;
        }
        const bool sameDirection =
            edgeDirectionInFace(mesh, c, e, f) == edgeDirectionInFace(mesh, c, e, g);
        const signed char wanted = static_cast<signed char>(flip[f] ^ (sameDirection ? 1 : 0));
        if (flip[g] < 0)
        {
          flip[g] = wanted;
          stack.push_back(g);
        }
        else if (flip[g] != wanted)
        {
          r.orientable = false;
        }
      }
    }
  }

  for (const auto& loop : boundaryLoops(mesh, c))
  {
    r.boundaryLoopSizes.push_back(static_cast<int>(loop.size()));
  }
  std::sort(r.boundaryLoopSizes.rbegin(), r.boundaryLoopSizes.rend());

  if (r.componentCount == 1 && r.orientable && r.nonManifoldEdgeCount == 0 &&
      r.nonManifoldVertexCount == 0)
  {
    const int twiceGenus = 2 - r.eulerCharacteristic - static_cast<int>(r.boundaryLoopSizes.size());
    r.genus = twiceGenus >= 0 && twiceGenus % 2 == 0 ? twiceGenus / 2 : -1;
  }
  return r;
}

std::vector<std::vector<int>> boundaryLoops(const TriangleMesh& mesh, const MeshConnectivity& c)
{
  // Boundary edges as directed in their faces; walk them vertex to vertex.
  std::vector<int> boundaryEdges;
  for (int e = 0; e < c.edgeCount(); ++e)
  {
    if (c.isBoundaryEdge(e))
    {
      boundaryEdges.push_back(e);
    }
  }
  std::vector<char> usedEdge(c.edgeCount(), 0);
  // The boundary edges at each vertex (an index over boundary vertices only: a tube of a
  // million vertices has a few thousand on its boundary).
  std::unordered_map<int, std::vector<std::pair<int, int>>> incident; // (edge, other vertex)
  incident.reserve(2 * boundaryEdges.size());
  for (int e : boundaryEdges)
  {
    incident[c.edges[e][0]].push_back({e, c.edges[e][1]});
    incident[c.edges[e][1]].push_back({e, c.edges[e][0]});
  }

  std::vector<std::vector<int>> loops;
  for (int start : boundaryEdges)
  {
    if (usedEdge[start])
    {
      continue;
    }
    // Start in the direction the face lists the edge.
    const int f = c.edgeFaces[start][0];
    int from = c.edges[start][0], to = c.edges[start][1];
    for (int k = 0; k < 3; ++k)
    {
      if (c.faceEdges[f][k] == start)
      {
        from = mesh.F(f, k);
        to = mesh.F(f, (k + 1) % 3);
      }
    }
    std::vector<int> loop = {from};
    usedEdge[start] = 1;
    int current = to;
    while (current != from)
    {
      loop.push_back(current);
      int nextEdge = -1, nextVertex = -1;
      for (const auto& [e, w] : incident[current])
      {
        if (!usedEdge[e])
        {
          nextEdge = e;
          nextVertex = w;
          break;
        }
      }
      if (nextEdge < 0)
      {
        break; // open chain at a non-manifold vertex; reported elsewhere
      }
      usedEdge[nextEdge] = 1;
      current = nextVertex;
    }
    loops.push_back(std::move(loop));
  }
  return loops;
}

std::vector<std::string> tubeProblems(const TopologyReport& r)
{
  std::vector<std::string> problems;
  if (r.faceCount == 0)
  {
    problems.push_back("the surface has no triangles");
    return problems;
  }
  if (r.nonFiniteVertexCount > 0)
  {
    problems.push_back(std::to_string(r.nonFiniteVertexCount) +
                       " vertices with NaN or infinite coordinates");
  }
  if (r.degenerateFaceCount > 0)
  {
    problems.push_back(std::to_string(r.degenerateFaceCount) +
                       " degenerate (zero-area) triangles, first ids " +
                       joinInts(r.degenerateFaces) + "; clean the mesh first");
  }
  if (r.nonManifoldEdgeCount > 0)
  {
    std::ostringstream out;
    out << r.nonManifoldEdgeCount << " non-manifold edges (shared by more than two triangles), "
        << "first between vertices " << r.nonManifoldEdges[0][0] << " and "
        << r.nonManifoldEdges[0][1];
    problems.push_back(out.str());
  }
  if (r.nonManifoldVertexCount > 0)
  {
    problems.push_back(std::to_string(r.nonManifoldVertexCount) +
                       " non-manifold vertices (where separate sheets touch), first ids " +
                       joinInts(r.nonManifoldVertices));
  }
  if (r.componentCount != 1)
  {
    problems.push_back(std::to_string(r.componentCount) +
                       " separate components; a tube is one connected surface");
  }
  if (!r.orientable)
  {
    problems.push_back("the surface is not orientable");
  }
  const auto loops = r.boundaryLoopSizes.size();
  if (loops == 0)
  {
    problems.push_back("closed surface without boundary; a tube has exactly 2 boundary loops");
  }
  else if (loops != 2)
  {
    problems.push_back(std::to_string(loops) +
                       (loops == 1 ? " boundary loop (" : " boundary loops (") +
                       joinInts(r.boundaryLoopSizes) + " edges); a tube has exactly 2");
  }
  if (r.genus > 0)
  {
    problems.push_back("genus " + std::to_string(r.genus) + " (" + std::to_string(r.genus) +
                       (r.genus == 1 ? " handle" : " handles") + "); a tube has genus 0");
  }
  return problems;
}

TopologyReport validateTube(const TriangleMesh& mesh)
{
  if (mesh.faceCount() == 0)
  {
    throw InvalidInputError("the surface has no triangles");
  }
  const TopologyReport report = analyzeTopology(mesh);
  const auto problems = tubeProblems(report);
  if (!problems.empty())
  {
    std::string message;
    for (size_t i = 0; i < problems.size(); ++i)
    {
      message += (i ? "; " : "") + problems[i];
    }
    if (report.nonFiniteVertexCount > 0)
    {
      throw InvalidInputError(message);
    }
    throw TopologyError(message);
  }
  return report;
}

std::string TopologyReport::toString() const
{
  std::ostringstream out;
  out << "vertices " << vertexCount << " (unused " << unusedVertexCount << "), edges " << edgeCount
      << ", triangles " << faceCount << "\n";
  out << "components " << componentCount << ", boundary loops " << boundaryLoopSizes.size();
  if (!boundaryLoopSizes.empty())
  {
    out << " (" << joinInts(boundaryLoopSizes) << " edges)";
  }
  out << "\n";
  out << "Euler characteristic " << eulerCharacteristic << ", genus ";
  if (genus >= 0)
  {
    out << genus;
  }
  else
  {
    out << "undefined";
  }
  out << "\n";
  out << "non-manifold edges " << nonManifoldEdgeCount << ", non-manifold vertices "
      << nonManifoldVertexCount << "\n";
  out << "orientable " << (orientable ? "yes" : "no") << ", inconsistently oriented edges "
      << inconsistentlyOrientedEdgeCount << "\n";
  out << "degenerate triangles " << degenerateFaceCount << ", non-finite vertices "
      << nonFiniteVertexCount << "\n";
  return out.str();
}

} // namespace tubular
