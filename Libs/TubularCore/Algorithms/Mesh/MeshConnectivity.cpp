#include "Mesh/MeshConnectivity.h"

#include "Core/Errors.h"

#include <algorithm>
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

  // Group the 3m half-edges by their undirected key (lo, hi): a counting sort by lo, then each
  // vertex's few entries by hi. Equal keys form one edge; edges come out ordered by (lo, hi).
  std::vector<int> lowCounts(static_cast<size_t>(n) + 1, 0);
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
      ++lowCounts[static_cast<size_t>(std::min(a, b)) + 1];
    }
  }
  std::partial_sum(lowCounts.begin(), lowCounts.end(), lowCounts.begin());
  struct HalfEdge
  {
    int high;
    int corner; // 3 f + k
  };
  std::vector<HalfEdge> halfEdges(static_cast<size_t>(3) * m);
  {
    std::vector<int> fill(lowCounts.begin(), lowCounts.end() - 1);
    for (int f = 0; f < m; ++f)
    {
      for (int k = 0; k < 3; ++k)
      {
        const int a = mesh.F(f, k), b = mesh.F(f, (k + 1) % 3);
        halfEdges[fill[std::min(a, b)]++] = {std::max(a, b), 3 * f + k};
      }
    }
  }
  c.faceEdges.assign(m, {-1, -1, -1});
  c.edges.reserve(static_cast<size_t>(3) * m / 2 + 16);
  c.edgeFaces.reserve(c.edges.capacity());
  c.edgeFaceCount.reserve(c.edges.capacity());
  for (int low = 0; low < n; ++low)
  {
    HalfEdge* begin = halfEdges.data() + lowCounts[low];
    HalfEdge* end = halfEdges.data() + lowCounts[low + 1];
    // A vertex has a handful of edges: insertion sort by (high, corner) keeps the order stable.
    for (HalfEdge* i = begin + 1; i < end; ++i)
    {
      const HalfEdge value = *i;
      HalfEdge* j = i;
      while (j > begin &&
             (j[-1].high > value.high || (j[-1].high == value.high && j[-1].corner > value.corner)))
      {
        *j = j[-1];
        --j;
      }
      *j = value;
    }
    for (HalfEdge* i = begin; i < end;)
    {
      HalfEdge* j = i;
      while (j < end && j->high == i->high)
      {
        ++j;
      }
      const int e = static_cast<int>(c.edges.size());
      c.edges.push_back({low, i->high});
      std::array<int, 2> faces = {-1, -1};
      int count = 0;
      for (HalfEdge* k = i; k < j; ++k)
      {
        const int f = k->corner / 3;
        if (count < 2)
        {
          faces[count] = f;
        }
        ++count;
        c.faceEdges[f][k->corner % 3] = e;
      }
      c.edgeFaces.push_back(faces);
      c.edgeFaceCount.push_back(count);
      i = j;
    }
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

std::vector<int> vertexComponents(const TriangleMesh& mesh)
{
  std::vector<int> parent(mesh.vertexCount());
  std::iota(parent.begin(), parent.end(), 0);
  const auto find = [&](int v)
  {
    while (parent[v] != v)
    {
      v = parent[v] = parent[parent[v]];
    }
    return v;
  };
  std::vector<char> used(mesh.vertexCount(), 0);
  for (int f = 0; f < mesh.faceCount(); ++f)
  {
    used[mesh.F(f, 0)] = used[mesh.F(f, 1)] = used[mesh.F(f, 2)] = 1;
    for (int k = 1; k < 3; ++k)
    {
      parent[find(mesh.F(f, k))] = find(mesh.F(f, 0));
    }
  }
  std::vector<int> label(mesh.vertexCount(), -1), out(mesh.vertexCount(), -1);
  int next = 0;
  for (int v = 0; v < mesh.vertexCount(); ++v)
  {
    if (!used[v])
    {
      continue;
    }
    const int root = find(v);
    if (label[root] < 0)
    {
      label[root] = next++;
    }
    out[v] = label[root];
  }
  return out;
}

} // namespace tubular
