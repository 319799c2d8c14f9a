#include "Mesh/ShortestPath.h"

#include <algorithm>
#include <functional>
#include <limits>
#include <queue>

namespace tubular
{

EdgeDistanceResult edgeDistances(const TriangleMesh& mesh, const MeshConnectivity& c,
                                 const std::vector<int>& sources,
                                 const std::vector<double>& sourceDistances,
                                 const EdgeDistanceOptions& options)
{
  const int n = mesh.vertexCount();
  EdgeDistanceResult result;
  result.distance.assign(n, std::numeric_limits<double>::infinity());
  result.previous.assign(n, -1);
  using Entry = std::pair<double, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> queue;
  for (size_t i = 0; i < sources.size(); ++i)
  {
    const int s = sources[i];
    if (sourceDistances[i] < result.distance[s])
    {
      result.distance[s] = sourceDistances[i];
      queue.push({sourceDistances[i], s});
    }
  }
  std::vector<char> settled(n, 0);
  while (!queue.empty())
  {
    const auto [d, v] = queue.top();
    queue.pop();
    if (settled[v] || d > result.distance[v])
    {
      continue;
    }
    settled[v] = 1;
    if (options.targets && (*options.targets)[v])
    {
      result.reachedTarget = v;
      break;
    }
    for (int k = c.vertexEdgeOffsets[v]; k < c.vertexEdgeOffsets[v + 1]; ++k)
    {
      const int w = c.otherVertex(c.vertexEdges[k], v);
      if (settled[w] ||
          (options.blocked && (*options.blocked)[w] && !(options.targets && (*options.targets)[w])))
      {
        continue;
      }
      const double candidate = d + (mesh.V.row(v) - mesh.V.row(w)).norm();
      if (options.maximumDistance >= 0.0 && candidate > options.maximumDistance)
      {
        continue;
      }
      if (candidate < result.distance[w])
      {
        result.distance[w] = candidate;
        result.previous[w] = v;
        queue.push({candidate, w});
      }
    }
  }
  return result;
}

std::vector<int> tracePath(const EdgeDistanceResult& result, int target)
{
  std::vector<int> path;
  for (int v = target; v >= 0; v = result.previous[v])
  {
    path.push_back(v);
  }
  std::reverse(path.begin(), path.end());
  return path;
}

} // namespace tubular
