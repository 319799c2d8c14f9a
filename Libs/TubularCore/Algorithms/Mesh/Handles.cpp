#include "Mesh/Handles.h"

#include "Mesh/MeshConnectivity.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numeric>
#include <queue>

namespace tubular
{

std::vector<HandleLoop> findHandleLoops(const TriangleMesh& mesh)
{
  const MeshConnectivity c = buildConnectivity(mesh);
  const int n = mesh.vertexCount();
  if (n == 0 || mesh.faceCount() == 0)
  {
    return {};
  }
  // Shortest-path tree from the first used vertex.
  std::vector<double> distance(n, std::numeric_limits<double>::infinity());
  std::vector<int> parent(n, -1), parentEdge(n, -1), depth(n, 0);
  const int root = mesh.F(0, 0);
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
      const double candidate = d + (mesh.V.row(v) - mesh.V.row(w)).norm();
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
      dualEdges.push_back({distance[a] + distance[b] + (mesh.V.row(a) - mesh.V.row(b)).norm(), e});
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
  loops.resize(loops.size() / 2);
  return loops;
}

} // namespace tubular
