#include "Mesh/TubeOrientation.h"

#include "Core/Errors.h"
#include "Mesh/MeshGeometry.h"
#include "Mesh/MeshTopology.h"

#include <algorithm>
#include <cmath>

namespace tubular
{

namespace
{

// Makes every face agree with its neighbours, starting from face 0 of each component; keeps
// the corner-to-edge table of `c` in step with the faces it turns.
int orientConsistently(TriangleMesh& mesh, MeshConnectivity& c)
{
  const int m = mesh.faceCount();
  std::vector<signed char> visited(m, 0);
  int flipped = 0;
  for (int seed = 0; seed < m; ++seed)
  {
    if (visited[seed])
    {
      continue;
    }
    visited[seed] = 1;
    std::vector<int> stack = {seed};
    while (!stack.empty())
    {
      const int f = stack.back();
      stack.pop_back();
      for (int k = 0; k < 3; ++k)
      {
        const int e = c.faceEdges[f][k];
        const int g = c.otherFace(e, f);
        if (g < 0 || visited[g])
        {
          continue;
        }
        // Corner order may have changed by earlier flips; compare directions through cornerOf.
        const int a = c.edges[e][0], b = c.edges[e][1];
        const bool forwardInF = mesh.F(f, (cornerOf(mesh.F, f, a) + 1) % 3) == b;
        const bool forwardInG = mesh.F(g, (cornerOf(mesh.F, g, a) + 1) % 3) == b;
        if (forwardInF == forwardInG)
        {
          // (a, b, c) -> (a, c, b): the edges from corners 0, 1, 2 become the old 2, 1, 0.
          std::swap(mesh.F(g, 1), mesh.F(g, 2));
          std::swap(c.faceEdges[g][0], c.faceEdges[g][2]);
          ++flipped;
        }
        visited[g] = 1;
        stack.push_back(g);
      }
    }
  }
  return flipped;
}

} // namespace

int orientOutward(TriangleMesh& mesh)
{
  MeshConnectivity c = buildConnectivity(mesh);
  return orientOutward(mesh, c);
}

int orientOutward(TriangleMesh& mesh, MeshConnectivity& c)
{
  int flipped = orientConsistently(mesh, c);
  const double volume = cappedSignedVolume(mesh, boundaryLoops(mesh, c));
  const double scale = boundingBoxDiagonal(mesh);
  // A flat surface has no inside; keep the orientation it has.
  if (volume < -1e-12 * scale * scale * scale)
  {
    mesh.F.col(1).swap(mesh.F.col(2));
    for (auto& edges : c.faceEdges)
    {
      std::swap(edges[0], edges[2]);
    }
    flipped = mesh.faceCount() - flipped;
  }
  return flipped;
}

TubeEnds identifyTubeEnds(const TriangleMesh& mesh, const MeshConnectivity& c,
                          const std::optional<Eigen::Vector3d>& nearFirstEnd)
{
  auto loops = boundaryLoops(mesh, c);
  if (loops.size() != 2)
  {
    throw TopologyError(std::to_string(loops.size()) + " boundary loops; a tube has exactly 2");
  }
  const Eigen::Vector3d c0 = loopCentroid(mesh, loops[0]);
  const Eigen::Vector3d c1 = loopCentroid(mesh, loops[1]);
  bool swapEnds = false;
  if (nearFirstEnd)
  {
    swapEnds = (c1 - *nearFirstEnd).norm() < (c0 - *nearFirstEnd).norm();
  }
  else
  {
    const double tolerance = 1e-9 * std::max(1.0, boundingBoxDiagonal(mesh));
    bool decided = false;
    for (int axis : {2, 0, 1}) // superior, then right, then anterior
    {
      if (std::abs(c0[axis] - c1[axis]) > tolerance)
      {
        swapEnds = c1[axis] < c0[axis];
        decided = true;
        break;
      }
    }
    if (!decided)
    {
      swapEnds = loopLength(mesh, loops[1]) < loopLength(mesh, loops[0]);
    }
  }
  if (swapEnds)
  {
    std::swap(loops[0], loops[1]);
  }
  TubeEnds ends;
  ends.first = std::move(loops[0]);
  ends.second = std::move(loops[1]);
  // The second end runs against its faces' edges to follow the increasing angle.
  std::reverse(ends.second.begin() + 1, ends.second.end());
  return ends;
}

TubeEnds tubeEndsContaining(const TriangleMesh& mesh, const MeshConnectivity& c, int firstEndVertex)
{
  auto loops = boundaryLoops(mesh, c);
  if (loops.size() != 2)
  {
    throw TopologyError(std::to_string(loops.size()) + " boundary loops; a tube has exactly 2");
  }
  if (std::find(loops[1].begin(), loops[1].end(), firstEndVertex) != loops[1].end())
  {
    std::swap(loops[0], loops[1]);
  }
  TubeEnds ends;
  ends.first = std::move(loops[0]);
  ends.second = std::move(loops[1]);
  std::reverse(ends.second.begin() + 1, ends.second.end());
  return ends;
}

} // namespace tubular
