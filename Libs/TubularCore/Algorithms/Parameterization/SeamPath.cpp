#include "Parameterization/SeamPath.h"

#include "Core/Errors.h"
#include "Mesh/ShortestPath.h"

#include <algorithm>

namespace tubular
{

namespace
{

// Marks the faces of the fan that starts at `face` and turns around v, counter-clockwise when
// `counterClockwise`, until it has marked a face whose last corner (in the order v, a, b) is
// `stopVertex`, or reaches the boundary.
void markFan(const TriangleMesh& mesh, const MeshConnectivity& c, Faces& periods, int face, int v,
             bool counterClockwise, int stopVertex)
{
  const int limit = c.vertexFaceOffsets[v + 1] - c.vertexFaceOffsets[v];
  for (int steps = 0; face >= 0; ++steps)
  {
    if (steps > limit)
    {
      throw InvalidInputError("the seam path crosses itself near vertex " + std::to_string(v));
    }
    const int k = cornerOf(mesh.F, face, v);
    periods(face, k) = 1;
    if (stopVertex >= 0 && mesh.F(face, (k + 2) % 3) == stopVertex)
    {
      return;
    }
    face = counterClockwise ? nextFaceAroundVertex(mesh, c, face, v)
                            : previousFaceAroundVertex(mesh, c, face, v);
  }
  if (stopVertex >= 0)
  {
    throw InvalidInputError("the seam path reaches a boundary at vertex " + std::to_string(v) +
                            " before its end");
  }
}

} // namespace

Seam seamAlongPath(const TriangleMesh& mesh, const MeshConnectivity& c, const TubeEnds& ends,
                   const std::vector<int>& path)
{
  if (path.size() < 2)
  {
    throw InvalidInputError("a seam path needs at least two vertices");
  }
  std::vector<char> onFirst(mesh.vertexCount(), 0), onSecond(mesh.vertexCount(), 0),
      seen(mesh.vertexCount(), 0);
  for (int v : ends.first)
  {
    onFirst[v] = 1;
  }
  for (int v : ends.second)
  {
    onSecond[v] = 1;
  }
  if (!onFirst[path.front()] || !onSecond[path.back()])
  {
    throw InvalidInputError("a seam path must run from the first end to the second end");
  }
  for (size_t k = 0; k < path.size(); ++k)
  {
    const int v = path[k];
    if (seen[v])
    {
      throw InvalidInputError("the seam path visits vertex " + std::to_string(v) + " twice");
    }
    seen[v] = 1;
    if (k > 0 && k + 1 < path.size() && (onFirst[v] || onSecond[v]))
    {
      throw InvalidInputError("the seam path touches a boundary at vertex " + std::to_string(v));
    }
    if (k > 0 && c.findEdge(path[k - 1], v) < 0)
    {
      throw InvalidInputError("seam path vertices " + std::to_string(path[k - 1]) + " and " +
                              std::to_string(v) + " are not joined by an edge");
    }
  }

  Seam seam;
  seam.path = path;
  seam.periods = Faces::Zero(mesh.faceCount(), 3);
  for (size_t k = 0; k < path.size(); ++k)
  {
    const int v = path[k];
    if (k + 1 < path.size())
    {
      // The face left of the edge v -> next lists that edge in its corner order.
      const int face = faceWithDirectedEdge(mesh, c, v, path[k + 1]);
      if (face < 0)
      {
        throw InvalidInputError("the faces along the seam are not consistently oriented");
      }
      markFan(mesh, c, seam.periods, face, v, true, k > 0 ? path[k - 1] : -1);
    }
    else
    {
      const int face = faceWithDirectedEdge(mesh, c, path[k - 1], v);
      if (face < 0)
      {
        throw InvalidInputError("the faces along the seam are not consistently oriented");
      }
      markFan(mesh, c, seam.periods, face, v, false, -1);
    }
  }

  // Every interior edge must see the same jump from both of its faces.
  for (int e = 0; e < c.edgeCount(); ++e)
  {
    if (c.edgeFaceCount[e] != 2)
    {
      continue;
    }
    int jump[2];
    for (int side = 0; side < 2; ++side)
    {
      const int f = c.edgeFaces[e][side];
      const int ka = cornerOf(mesh.F, f, c.edges[e][0]);
      const int kb = cornerOf(mesh.F, f, c.edges[e][1]);
      jump[side] = seam.periods(f, ka) - seam.periods(f, kb);
    }
    if (jump[0] != jump[1])
    {
      throw InvalidInputError("the seam path does not cut the surface cleanly at the edge " +
                              std::to_string(c.edges[e][0]) + "-" + std::to_string(c.edges[e][1]));
    }
  }
  return seam;
}

Seam shortestSeam(const TriangleMesh& mesh, const MeshConnectivity& c, const TubeEnds& ends,
                  int startVertex)
{
  std::vector<char> blocked(mesh.vertexCount(), 0), targets(mesh.vertexCount(), 0);
  for (int v : ends.first)
  {
    blocked[v] = 1;
  }
  for (int v : ends.second)
  {
    targets[v] = 1;
  }
  std::vector<int> sources;
  if (startVertex >= 0)
  {
    if (startVertex >= mesh.vertexCount() || !blocked[startVertex])
    {
      throw InvalidInputError("the seam must start on the first end; vertex " +
                              std::to_string(startVertex) + " is not on it");
    }
    sources = {startVertex};
  }
  else
  {
    sources = ends.first;
  }
  EdgeDistanceOptions options;
  options.blocked = &blocked;
  options.targets = &targets;
  const EdgeDistanceResult result =
      edgeDistances(mesh, c, sources, std::vector<double>(sources.size(), 0.0), options);
  if (result.reachedTarget < 0)
  {
    throw TopologyError("no path joins the two ends of the tube");
  }
  return seamAlongPath(mesh, c, ends, tracePath(result, result.reachedTarget));
}

} // namespace tubular
