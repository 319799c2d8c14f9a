#include "Mesh/MeshConnectivity.h"

#include "Core/Errors.h"

#include <algorithm>
#include <cstdint>
#include <numeric>

namespace tubular
{

namespace
{

std::vector<int> offsetsFromCounts(const std::vector<int>& counts)
{
  std::vector<int> offsets(counts.size() + 1, 0);
  std::partial_sum(counts.begin(), counts.end(), offsets.begin() + 1);
  return offsets;
}

} // namespace

int MeshConnectivity::findEdge(int a, int b) const
{
  for (int k = vertexEdgeOffsets[a]; k < vertexEdgeOffsets[a + 1]; ++k)
  {
    const int e = vertexEdges[k];
    if (otherVertex(e, a) == b)
    {
      return e;
    }
  }
  return -1;
}

MeshConnectivity buildConnectivity(const TriangleMesh& mesh)
{
  const int n = mesh.vertexCount();
  const int m = mesh.faceCount();
  MeshConnectivity c;

  // Sort the 3m half-edges by their undirected key; equal keys form one edge.
  std::vector<std::pair<std::uint64_t, int>> halfEdges;
  halfEdges.reserve(static_cast<size_t>(3) * m);
  for (int f = 0; f < m; ++f)
  {
    for (int k = 0; k < 3; ++k)
    {
      const int a = mesh.F(f, k);
      const int b = mesh.F(f, (k + 1) % 3);
      if (a < 0 || a >= n || b < 0 || b >= n)
      {
        throw InvalidInputError("face " + std::to_string(f) + " refers to vertex " +
                                std::to_string(a < 0 || a >= n ? a : b) + " but the mesh has " +
                                std::to_string(n) + " vertices");
      }
      const auto lo = static_cast<std::uint64_t>(std::min(a, b));
      const auto hi = static_cast<std::uint64_t>(std::max(a, b));
      halfEdges.emplace_back((lo << 32) | hi, 3 * f + k);
    }
  }
  std::sort(halfEdges.begin(), halfEdges.end());

  c.faceEdges.assign(m, {-1, -1, -1});
  for (size_t i = 0; i < halfEdges.size();)
  {
    size_t j = i;
    while (j < halfEdges.size() && halfEdges[j].first == halfEdges[i].first)
    {
      ++j;
    }
    const int e = static_cast<int>(c.edges.size());
    const std::uint64_t key = halfEdges[i].first;
    c.edges.push_back({static_cast<int>(key >> 32), static_cast<int>(key & 0xffffffffu)});
    std::array<int, 2> faces = {-1, -1};
    int count = 0;
    for (size_t k = i; k < j; ++k)
    {
      const int f = halfEdges[k].second / 3;
      if (count < 2)
      {
        faces[count] = f;
      }
      ++count;
      c.faceEdges[f][halfEdges[k].second % 3] = e;
    }
    c.edgeFaces.push_back(faces);
    c.edgeFaceCount.push_back(count);
    i = j;
  }

  std::vector<int> counts(n, 0);
  for (int f = 0; f < m; ++f)
  {
    for (int k = 0; k < 3; ++k)
    {
      ++counts[mesh.F(f, k)];
    }
  }
  c.vertexFaceOffsets = offsetsFromCounts(counts);
  c.vertexFaces.assign(c.vertexFaceOffsets.back(), -1);
  std::vector<int> fill(c.vertexFaceOffsets.begin(), c.vertexFaceOffsets.end() - 1);
  for (int f = 0; f < m; ++f)
  {
    for (int k = 0; k < 3; ++k)
    {
      const int v = mesh.F(f, k);
      // A degenerate face with a repeated vertex is listed once per corner; harmless.
      c.vertexFaces[fill[v]++] = f;
    }
  }

  std::fill(counts.begin(), counts.end(), 0);
  for (const auto& e : c.edges)
  {
    ++counts[e[0]];
    if (e[1] != e[0])
    {
      ++counts[e[1]];
    }
  }
  c.vertexEdgeOffsets = offsetsFromCounts(counts);
  c.vertexEdges.assign(c.vertexEdgeOffsets.back(), -1);
  fill.assign(c.vertexEdgeOffsets.begin(), c.vertexEdgeOffsets.end() - 1);
  for (int e = 0; e < c.edgeCount(); ++e)
  {
    c.vertexEdges[fill[c.edges[e][0]]++] = e;
    if (c.edges[e][1] != c.edges[e][0])
    {
      c.vertexEdges[fill[c.edges[e][1]]++] = e;
    }
  }
  return c;
}

int cornerOf(const Faces& F, int f, int v)
{
  for (int k = 0; k < 3; ++k)
  {
    if (F(f, k) == v)
    {
      return k;
    }
  }
  return -1;
}

int nextFaceAroundVertex(const TriangleMesh& mesh, const MeshConnectivity& c, int f, int v)
{
  const int k = cornerOf(mesh.F, f, v);
  // Edge from corner k+2 to corner k, i.e. between v and the last corner in the order (v, a, b).
  const int e = c.faceEdges[f][(k + 2) % 3];
  return c.otherFace(e, f);
}

int previousFaceAroundVertex(const TriangleMesh& mesh, const MeshConnectivity& c, int f, int v)
{
  const int k = cornerOf(mesh.F, f, v);
  const int e = c.faceEdges[f][k];
  return c.otherFace(e, f);
}

int faceWithDirectedEdge(const TriangleMesh& mesh, const MeshConnectivity& c, int a, int b)
{
  for (int i = c.vertexFaceOffsets[a]; i < c.vertexFaceOffsets[a + 1]; ++i)
  {
    const int f = c.vertexFaces[i];
    const int k = cornerOf(mesh.F, f, a);
    if (mesh.F(f, (k + 1) % 3) == b)
    {
      return f;
    }
  }
  return -1;
}

} // namespace tubular
