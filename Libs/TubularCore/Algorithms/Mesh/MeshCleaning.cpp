#include "Mesh/MeshCleaning.h"

#include <algorithm>
#include <numeric>

namespace tubular
{

DerivedMesh mergeDuplicateVertices(const TriangleMesh& mesh)
{
  const int n = mesh.vertexCount();
  // Sort copies of the points (contiguous, so the sort runs in cache), ties by index.
  struct Point
  {
    double x, y, z;
    int vertex;
  };
  std::vector<Point> points(n);
  for (int v = 0; v < n; ++v)
  {
    points[v] = {mesh.V(v, 0), mesh.V(v, 1), mesh.V(v, 2), v};
  }
  std::sort(points.begin(), points.end(),
            [](const Point& a, const Point& b)
            {
              if (a.x != b.x)
              {
                return a.x < b.x;
              }
              if (a.y != b.y)
              {
                return a.y < b.y;
              }
              if (a.z != b.z)
              {
                return a.z < b.z;
              }
              return a.vertex < b.vertex;
            });
  std::vector<int> representative(n);
  for (int i = 0; i < n; ++i)
  {
    const Point& p = points[i];
    const bool sameAsPrevious =
        i > 0 && p.x == points[i - 1].x && p.y == points[i - 1].y && p.z == points[i - 1].z;
    representative[p.vertex] = sameAsPrevious ? representative[points[i - 1].vertex] : p.vertex;
  }
  TriangleMesh merged;
  merged.V = mesh.V;
  std::vector<int> rows;
  rows.reserve(mesh.faceCount());
  for (int f = 0; f < mesh.faceCount(); ++f)
  {
    const int a = representative[mesh.F(f, 0)];
    const int b = representative[mesh.F(f, 1)];
    const int c = representative[mesh.F(f, 2)];
    if (a != b && b != c && c != a)
    {
      rows.push_back(f);
    }
  }
  merged.F.resize(static_cast<Eigen::Index>(rows.size()), 3);
  for (size_t i = 0; i < rows.size(); ++i)
  {
    for (int k = 0; k < 3; ++k)
    {
      merged.F(static_cast<Eigen::Index>(i), k) = representative[mesh.F(rows[i], k)];
    }
  }
  DerivedMesh result = removeUnusedVertices(merged);
  result.sourceFace.assign(rows.begin(), rows.end());
  return result;
}

DerivedMesh removeUnusedVertices(const TriangleMesh& mesh)
{
  std::vector<int> newIndex(mesh.vertexCount(), -1);
  DerivedMesh result;
  for (int f = 0; f < mesh.faceCount(); ++f)
  {
    for (int k = 0; k < 3; ++k)
    {
      int& slot = newIndex[mesh.F(f, k)];
      if (slot < 0)
      {
        slot = 0; // mark; numbered below in vertex order to keep the input's order
      }
    }
  }
  for (int v = 0; v < mesh.vertexCount(); ++v)
  {
    if (newIndex[v] >= 0)
    {
      newIndex[v] = static_cast<int>(result.sourceVertex.size());
      result.sourceVertex.push_back(v);
    }
  }
  result.mesh.V.resize(static_cast<Eigen::Index>(result.sourceVertex.size()), 3);
  for (size_t i = 0; i < result.sourceVertex.size(); ++i)
  {
    result.mesh.V.row(static_cast<Eigen::Index>(i)) = mesh.V.row(result.sourceVertex[i]);
  }
  result.mesh.F.resize(mesh.faceCount(), 3);
  result.sourceFace.resize(mesh.faceCount());
  for (int f = 0; f < mesh.faceCount(); ++f)
  {
    for (int k = 0; k < 3; ++k)
    {
      result.mesh.F(f, k) = newIndex[mesh.F(f, k)];
    }
    result.sourceFace[f] = f;
  }
  return result;
}

DerivedMesh extractFaces(const TriangleMesh& mesh, const std::vector<char>& keep)
{
  TriangleMesh subset;
  subset.V = mesh.V;
  const auto kept = static_cast<Eigen::Index>(
      std::count_if(keep.begin(), keep.end(), [](char k) { return k != 0; }));
  subset.F.resize(kept, 3);
  Eigen::Index row = 0;
  std::vector<int> rows;
  for (int f = 0; f < mesh.faceCount(); ++f)
  {
    if (keep[f])
    {
      subset.F.row(row++) = mesh.F.row(f);
      rows.push_back(f);
    }
  }
  DerivedMesh result = removeUnusedVertices(subset);
  result.sourceFace = std::move(rows);
  return result;
}

TriangleMesh reversedWinding(const TriangleMesh& mesh)
{
  TriangleMesh reversed = mesh;
  reversed.F.col(1).swap(reversed.F.col(2));
  return reversed;
}

} // namespace tubular
