#include "Mesh/Handles.h"

#include "Core/Errors.h"
#include "Mesh/MeshConnectivity.h"
#include "Mesh/MeshTopology.h"
#include "Mesh/TubeOrientation.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numeric>
#include <queue>
#include <unordered_map>

namespace tubular
{

std::vector<HandleLoop> findHandleLoops(const TriangleMesh& mesh)
{
  if (mesh.vertexCount() == 0 || mesh.faceCount() == 0)
  {
    return {};
  }
  return handleLoopsThrough(mesh, buildConnectivity(mesh), mesh.F(0, 0), false, {});
}

std::vector<HandleLoop> handleLoopsThrough(const TriangleMesh& mesh, const MeshConnectivity& c,
                                           int root, bool all, const std::vector<char>& avoid)
{
  // Paths stay off avoided vertices unless there is no other way.
  const auto weight = [&avoid](int a, int b)
  {
    const bool off = (a < static_cast<int>(avoid.size()) && avoid[a]) ||
                     (b < static_cast<int>(avoid.size()) && avoid[b]);
    return off ? 1e6 : 1.0;
  };
  const int n = mesh.vertexCount();
  if (n == 0 || mesh.faceCount() == 0)
  {
    return {};
  }
  // Shortest-path tree from the root.
  std::vector<double> distance(n, std::numeric_limits<double>::infinity());
  std::vector<int> parent(n, -1), parentEdge(n, -1), depth(n, 0);
  using Entry = std::pair<double, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> heap;
  distance[root] = 0.0;
  heap.push({0.0, root});
  while (!heap.empty())
  {
    const auto [d, v] = heap.top();
    heap.pop();
    if (d > distance[v])
    {
      continue;
    }
    for (int k = c.vertexEdgeOffsets[v]; k < c.vertexEdgeOffsets[v + 1]; ++k)
    {
      const int e = c.vertexEdges[k];
      const int w = c.otherVertex(e, v);
      const double candidate = d + weight(v, w) * (mesh.V.row(v) - mesh.V.row(w)).norm();
      if (candidate < distance[w])
      {
        distance[w] = candidate;
        parent[w] = v;
        parentEdge[w] = e;
        depth[w] = depth[v] + 1;
        heap.push({candidate, w});
      }
    }
  }
  std::vector<char> inTree(c.edgeCount(), 0);
  for (int v = 0; v < n; ++v)
  {
    if (parentEdge[v] >= 0)
    {
      inTree[parentEdge[v]] = 1;
    }
  }
  // Spanning tree of the dual graph through the edges not in the tree, built greedily from the
  // edges whose loops through the root are longest (Kruskal on a maximum spanning tree): the
  // edges left over then close the shortest system of loops through the root.
  std::vector<char> inCotree(c.edgeCount(), 0);
  std::vector<std::pair<double, int>> dualEdges;
  for (int e = 0; e < c.edgeCount(); ++e)
  {
    if (!inTree[e] && c.edgeFaceCount[e] == 2)
    {
      const int a = c.edges[e][0], b = c.edges[e][1];
      dualEdges.push_back(
          {distance[a] + distance[b] + weight(a, b) * (mesh.V.row(a) - mesh.V.row(b)).norm(), e});
    }
  }
  std::sort(dualEdges.begin(), dualEdges.end(), std::greater<>());
  std::vector<int> set(mesh.faceCount());
  std::iota(set.begin(), set.end(), 0);
  const std::function<int(int)> find = [&](int f)
  {
    while (set[f] != f)
    {
      set[f] = set[set[f]];
      f = set[f];
    }
    return f;
  };
  for (const auto& [length, e] : dualEdges)
  {
    const int f = find(c.edgeFaces[e][0]), g = find(c.edgeFaces[e][1]);
    if (f != g)
    {
      set[f] = g;
      inCotree[e] = 1;
    }
  }
  // Each leftover edge closes a non-contractible loop: tree path, edge, tree path back, with
  // the common stem towards the root cut off.
  std::vector<HandleLoop> loops;
  for (int e = 0; e < c.edgeCount(); ++e)
  {
    if (inTree[e] || inCotree[e] || c.edgeFaceCount[e] != 2)
    {
      continue;
    }
    int a = c.edges[e][0], b = c.edges[e][1];
    if (!std::isfinite(distance[a]) || !std::isfinite(distance[b]))
    {
      continue;
    }
    std::vector<int> fromA = {a}, fromB = {b};
    while (a != b)
    {
      if (depth[a] >= depth[b])
      {
        a = parent[a];
        fromA.push_back(a);
      }
      else
      {
        b = parent[b];
        fromB.push_back(b);
      }
    }
    HandleLoop loop;
    loop.vertices = fromA;
    for (auto it = fromB.rbegin() + 1; it != fromB.rend(); ++it)
    {
      loop.vertices.push_back(*it);
    }
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (size_t i = 0; i < loop.vertices.size(); ++i)
    {
      const Eigen::Vector3d p = mesh.V.row(loop.vertices[i]).transpose();
      const Eigen::Vector3d q =
          mesh.V.row(loop.vertices[(i + 1) % loop.vertices.size()]).transpose();
      loop.length += (q - p).norm();
      centroid += p;
    }
    centroid /= static_cast<double>(loop.vertices.size());
    double nearest = std::numeric_limits<double>::infinity();
    for (const int v : loop.vertices)
    {
      const double d = (mesh.V.row(v).transpose() - centroid).norm();
      if (d < nearest)
      {
        nearest = d;
        loop.location = mesh.V.row(v).transpose();
      }
    }
    loops.push_back(std::move(loop));
  }
  std::sort(loops.begin(), loops.end(),
            [](const HandleLoop& x, const HandleLoop& y) { return x.length < y.length; });
  if (!all)
  {
    loops.resize(loops.size() / 2);
  }
  return loops;
}

namespace
{

// Cuts a consistently oriented closed manifold along the simple cycle `loop`, draws the two
// sides of the cut a little apart and closes each with a fan. False when `loop` is not a simple
// cycle of edges.
bool cutAlong(HandleCut& cut, const std::vector<int>& loop)
{
  TriangleMesh& mesh = cut.mesh;
  const MeshConnectivity c = buildConnectivity(mesh);
  const int k = static_cast<int>(loop.size());
  if (k < 3)
  {
    return false;
  }
  std::unordered_map<int, int> at;
  for (int i = 0; i < k; ++i)
  {
    if (!at.emplace(loop[i], i).second || c.findEdge(loop[i], loop[(i + 1) % k]) < 0)
    {
      return false;
    }
  }
  // At each loop vertex the faces fall into two fans, left (A) and right (B) of the loop's
  // direction: A runs from the face with the directed edge v -> next around v to the edge to
  // the previous loop vertex.
  std::vector<std::vector<int>> sideB(k);
  std::vector<Eigen::Vector3d> towardA(k), towardB(k);
  const auto centroid = [&mesh](int f)
  {
    return Eigen::Vector3d(
        (mesh.V.row(mesh.F(f, 0)) + mesh.V.row(mesh.F(f, 1)) + mesh.V.row(mesh.F(f, 2))) / 3.0);
  };
  for (int i = 0; i < k; ++i)
  {
    const int v = loop[i], next = loop[(i + 1) % k], prev = loop[(i + k - 1) % k];
    int f = -1;
    for (int j = c.vertexFaceOffsets[v]; j < c.vertexFaceOffsets[v + 1] && f < 0; ++j)
    {
      const int g = c.vertexFaces[j];
      const int corner = cornerOf(mesh.F, g, v);
      if (mesh.F(g, (corner + 1) % 3) == next)
      {
        f = g;
      }
    }
    if (f < 0)
    {
      return false;
    }
    std::vector<int> sideA;
    for (int guard = 0; guard <= c.vertexFaceOffsets[v + 1] - c.vertexFaceOffsets[v]; ++guard)
    {
      sideA.push_back(f);
      const int corner = cornerOf(mesh.F, f, v);
      const int b = mesh.F(f, (corner + 2) % 3);
      if (b == prev)
      {
        break;
      }
      f = c.otherFace(c.findEdge(v, b), f);
      if (f < 0)
      {
        return false;
      }
    }
    Eigen::Vector3d sumA = Eigen::Vector3d::Zero(), sumB = Eigen::Vector3d::Zero();
    for (int j = c.vertexFaceOffsets[v]; j < c.vertexFaceOffsets[v + 1]; ++j)
    {
      const int g = c.vertexFaces[j];
      if (std::find(sideA.begin(), sideA.end(), g) == sideA.end())
      {
        sideB[i].push_back(g);
        sumB += centroid(g);
      }
      else
      {
        sumA += centroid(g);
      }
    }
    if (sideB[i].empty())
    {
      return false;
    }
    towardA[i] = sumA / static_cast<double>(sideA.size());
    towardB[i] = sumB / static_cast<double>(sideB[i].size());
  }
  const int n = mesh.vertexCount();
  const int m = mesh.faceCount();
  TriangleMesh out;
  out.V.resize(n + k + 2, 3);
  out.V.topRows(n) = mesh.V;
  out.F.resize(m + 2 * k, 3);
  out.F.topRows(m) = mesh.F;
  // Each side's copy of a loop vertex moves a third of the way to its side's faces, so the two
  // closed sides do not touch.
  Eigen::Vector3d centreA = Eigen::Vector3d::Zero(), centreB = Eigen::Vector3d::Zero();
  for (int i = 0; i < k; ++i)
  {
    const Eigen::Vector3d p = mesh.V.row(loop[i]).transpose();
    const Eigen::Vector3d a = p + (towardA[i] - p) / 3.0, b = p + (towardB[i] - p) / 3.0;
    out.V.row(loop[i]) = a.transpose();
    out.V.row(n + i) = b.transpose();
    centreA += a;
    centreB += b;
    for (const int g : sideB[i])
    {
      out.F(g, cornerOf(mesh.F, g, loop[i])) = n + i;
    }
    cut.sourceVertex.push_back(cut.sourceVertex[loop[i]]);
  }
  out.V.row(n + k) = (centreA / k).transpose();
  out.V.row(n + k + 1) = (centreB / k).transpose();
  cut.sourceVertex.push_back(-1);
  cut.sourceVertex.push_back(-1);
  for (int i = 0; i < k; ++i)
  {
    const int j = (i + 1) % k;
    out.F.row(m + i) << loop[j], loop[i], n + k;
    out.F.row(m + k + i) << n + i, n + j, n + k + 1;
  }
  cut.sourceFace.resize(m + 2 * k, -1);
  mesh = std::move(out);
  return true;
}

} // namespace

HandleCut cutHandles(const TriangleMesh& mesh, const std::vector<char>& avoid,
                     int candidatesPerHandle)
{
  const TopologyReport start = analyzeTopology(mesh);
  if (!start.isCleanManifold() || !start.isClosed() || start.genus < 0)
  {
    throw TopologyError("cutting handles needs one closed, orientable manifold surface");
  }
  HandleCut cut;
  cut.mesh = mesh;
  orientOutward(cut.mesh);
  cut.sourceVertex.resize(mesh.vertexCount());
  std::iota(cut.sourceVertex.begin(), cut.sourceVertex.end(), 0);
  cut.sourceFace.resize(mesh.faceCount());
  std::iota(cut.sourceFace.begin(), cut.sourceFace.end(), 0);
  const auto avoided = [&](const HandleLoop& loop)
  {
    return std::any_of(loop.vertices.begin(), loop.vertices.end(),
                       [&](int v) { return v < static_cast<int>(avoid.size()) && avoid[v]; });
  };
  int genus = start.genus;
  while (genus > 0)
  {
    const MeshConnectivity c = buildConnectivity(cut.mesh);
    // A root on the surface (not an unused vertex) and not avoided.
    int root = cut.mesh.F(0, 0);
    for (int f = 0; f < cut.mesh.faceCount(); ++f)
    {
      const int v = cut.mesh.F(f, 0);
      if (v >= static_cast<int>(avoid.size()) || !avoid[v])
      {
        root = v;
        break;
      }
    }
    std::vector<HandleLoop> loops = handleLoopsThrough(cut.mesh, c, root, true, avoid);
    loops.erase(std::remove_if(loops.begin(), loops.end(), avoided), loops.end());
    if (loops.empty())
    {
      throw TopologyError("no loop around a handle was found away from the surface's caps");
    }
    // Bases spread over the loops (they run around and through the handles): the shortest
    // loop through one of them is the narrowest place of a handle near it.
    std::vector<int> candidates;
    size_t total = 0;
    for (const HandleLoop& loop : loops)
    {
      total += loop.vertices.size();
    }
    const size_t step = std::max<size_t>(1, total / std::max(1, candidatesPerHandle));
    size_t index = 0;
    for (const HandleLoop& loop : loops)
    {
      for (const int v : loop.vertices)
      {
        if (index++ % step == 0)
        {
          candidates.push_back(v);
        }
      }
    }
    HandleLoop best = loops.front();
    for (const int v : candidates)
    {
      for (const HandleLoop& loop : handleLoopsThrough(cut.mesh, c, v, false, avoid))
      {
        if (!avoided(loop))
        {
          if (loop.length < best.length)
          {
            best = loop;
          }
          break;
        }
      }
    }
    HandleLoop record = best;
    for (int& v : record.vertices)
    {
      v = cut.sourceVertex[v];
    }
    if (!cutAlong(cut, best.vertices))
    {
      throw TopologyError("a handle could not be cut along its loop");
    }
    const TopologyReport after = analyzeTopology(cut.mesh);
    if (!after.isCleanManifold() || after.genus != genus - 1)
    {
      throw TopologyError("cutting a handle did not lower the genus");
    }
    cut.cuts.push_back(std::move(record));
    genus = after.genus;
  }
  return cut;
}

} // namespace tubular
