#include "Mesh/BoundaryEars.h"

#include "Mesh/MeshConnectivity.h"
#include "Mesh/MeshTopology.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <unordered_map>

namespace tubular
{

namespace
{

std::vector<int> boundaryLoopIds(const TriangleMesh& mesh, const MeshConnectivity& c)
{
  std::vector<int> loopId(mesh.vertexCount(), -1);
  const auto loops = boundaryLoops(mesh, c);
  for (size_t l = 0; l < loops.size(); ++l)
  {
    for (int v : loops[l])
    {
      loopId[v] = static_cast<int>(l);
    }
  }
  return loopId;
}

bool isEar(const std::vector<int>& loopId, int a, int b, int c)
{
  return loopId[a] >= 0 && loopId[a] == loopId[b] && loopId[b] == loopId[c];
}

Eigen::Vector3d faceNormal(const TriangleMesh& mesh, int a, int b, int c)
{
  const Eigen::Vector3d p = mesh.V.row(a), q = mesh.V.row(b), r = mesh.V.row(c);
  return (q - p).cross(r - p);
}

// Faces around boundary vertices, kept up to date while flipping.
class BoundaryFaceIndex
{
public:
  BoundaryFaceIndex(const TriangleMesh& mesh, const MeshConnectivity& c,
                    const std::vector<int>& boundaryVertices)
      : mesh_(mesh)
  {
    for (int v : boundaryVertices)
    {
      auto& faces = faces_[v];
      faces.assign(c.vertexFaces.begin() + c.vertexFaceOffsets[v],
                   c.vertexFaces.begin() + c.vertexFaceOffsets[v + 1]);
    }
  }

  // Face listing a -> b, where a is a boundary vertex; -1 if none.
  int faceWithDirectedEdge(int a, int b) const
  {
    const auto it = faces_.find(a);
    if (it == faces_.end())
    {
      return -1;
    }
    for (int f : it->second)
    {
      const int k = cornerOf(mesh_.F, f, a);
      if (mesh_.F(f, (k + 1) % 3) == b)
      {
        return f;
      }
    }
    return -1;
  }

  // Whether a boundary vertex a shares an edge with b.
  bool hasEdge(int a, int b) const
  {
    const auto it = faces_.find(a);
    if (it == faces_.end())
    {
      return false;
    }
    return std::any_of(it->second.begin(), it->second.end(),
                       [&](int f) { return cornerOf(mesh_.F, f, b) >= 0; });
  }

  void replace(int v, int oldFace, int newFace)
  {
    auto it = faces_.find(v);
    if (it != faces_.end())
    {
      std::replace(it->second.begin(), it->second.end(), oldFace, newFace);
    }
  }
  void add(int v, int f)
  {
    auto it = faces_.find(v);
    if (it != faces_.end() &&
        std::find(it->second.begin(), it->second.end(), f) == it->second.end())
    {
      it->second.push_back(f);
    }
  }
  void remove(int v, int f)
  {
    auto it = faces_.find(v);
    if (it != faces_.end())
    {
      it->second.erase(std::remove(it->second.begin(), it->second.end(), f), it->second.end());
    }
  }

private:
  const TriangleMesh& mesh_;
  std::unordered_map<int, std::vector<int>> faces_;
};

// The vertices of the boundary loops.
std::vector<int> boundaryVerticesOf(const std::vector<int>& loopId)
{
  std::vector<int> vertices;
  for (int v = 0; v < static_cast<int>(loopId.size()); ++v)
  {
    if (loopId[v] >= 0)
    {
      vertices.push_back(v);
    }
  }
  return vertices;
}

std::vector<int> earsAmong(const TriangleMesh& mesh, const MeshConnectivity& c,
                           const std::vector<int>& loopId, const std::vector<int>& boundary)
{
  std::vector<int> ears;
  for (int v : boundary)
  {
    for (int k = c.vertexFaceOffsets[v]; k < c.vertexFaceOffsets[v + 1]; ++k)
    {
      const int f = c.vertexFaces[k];
      // Counted once: at its first corner.
      if (mesh.F(f, 0) == v && isEar(loopId, mesh.F(f, 0), mesh.F(f, 1), mesh.F(f, 2)))
      {
        ears.push_back(f);
      }
    }
  }
  std::sort(ears.begin(), ears.end());
  return ears;
}

} // namespace

std::vector<int> findBoundaryEars(const TriangleMesh& mesh, const MeshConnectivity& c)
{
  const std::vector<int> loopId = boundaryLoopIds(mesh, c);
  return earsAmong(mesh, c, loopId, boundaryVerticesOf(loopId));
}

std::vector<int> findBoundaryEars(const TriangleMesh& mesh)
{
  return findBoundaryEars(mesh, buildConnectivity(mesh));
}

EarFlipResult flipBoundaryEars(TriangleMesh& mesh)
{
  return flipBoundaryEars(mesh, buildConnectivity(mesh));
}

EarFlipResult flipBoundaryEars(TriangleMesh& mesh, const MeshConnectivity& c)
{
  EarFlipResult result;
  const std::vector<int> loopId = boundaryLoopIds(mesh, c);
  const std::vector<int> boundary = boundaryVerticesOf(loopId);
  std::vector<int> ears = earsAmong(mesh, c, loopId, boundary);
  if (ears.empty())
  {
    return result;
  }
  BoundaryFaceIndex index(mesh, c, boundary);

  const auto tryFlip = [&](int f)
  {
    for (int k = 0; k < 3; ++k)
    {
      // Name the corners so that the edge to flip runs c -> a in f = (a, b, c).
      const int cc = mesh.F(f, k), a = mesh.F(f, (k + 1) % 3), b = mesh.F(f, (k + 2) % 3);
      const int g = index.faceWithDirectedEdge(a, cc);
      if (g < 0)
      {
        continue; // boundary edge
      }
      const int d = mesh.F(g, (cornerOf(mesh.F, g, cc) + 1) % 3);
      if (d == b || index.hasEdge(b, d) || isEar(loopId, a, b, d) || isEar(loopId, b, cc, d))
      {
        continue;
      }
      const Eigen::Vector3d before = faceNormal(mesh, a, b, cc) + faceNormal(mesh, a, cc, d);
      const Eigen::Vector3d n1 = faceNormal(mesh, a, b, d);
      const Eigen::Vector3d n2 = faceNormal(mesh, b, cc, d);
      const double scale = before.squaredNorm();
      if (n1.dot(before) <= 1e-9 * scale || n2.dot(before) <= 1e-9 * scale)
      {
        continue; // the flip would fold the quad or create a sliver
      }
      mesh.F.row(f) << a, b, d;
      mesh.F.row(g) << b, cc, d;
      // a leaves g, cc leaves f, b joins g, d joins f.
      index.remove(a, g);
      index.remove(cc, f);
      index.add(b, g);
      index.add(d, f);
      return true;
    }
    return false;
  };

  bool progress = true;
  while (!ears.empty() && progress)
  {
    progress = false;
    std::vector<int> remaining;
    for (int f : ears)
    {
      if (!isEar(loopId, mesh.F(f, 0), mesh.F(f, 1), mesh.F(f, 2)))
      {
        continue;
      }
      if (tryFlip(f))
      {
        ++result.flippedEdgeCount;
        progress = true;
      }
      else
      {
        remaining.push_back(f);
      }
    }
    ears = std::move(remaining);
  }
  result.remainingEars = ears;
  return result;
}

DerivedMesh trimEarTips(const TriangleMesh& mesh, const std::vector<int>& ears, int& trimmed)
{
  const MeshConnectivity c = buildConnectivity(mesh);
  std::vector<char> keep(mesh.faceCount(), 1);
  trimmed = 0;
  for (int f : ears)
  {
    int boundaryEdges = 0;
    for (int k = 0; k < 3; ++k)
    {
      boundaryEdges += c.isBoundaryEdge(c.faceEdges[f][k]);
    }
    if (boundaryEdges == 2)
    {
      keep[f] = 0;
      ++trimmed;
    }
  }
  return extractFaces(mesh, keep);
}

std::vector<int> boundaryFanFaces(const TriangleMesh& mesh, const MeshConnectivity& c, int& fans)
{
  const std::vector<int> loop = boundaryLoopIds(mesh, c);
  std::vector<int> faces;
  std::vector<char> touched(mesh.vertexCount(), 0), tried(mesh.vertexCount(), 0);
  fans = 0;
  // A fan's centre is an interior vertex next to the boundary.
  for (int b : boundaryVerticesOf(loop))
  {
    for (int j = c.vertexEdgeOffsets[b]; j < c.vertexEdgeOffsets[b + 1]; ++j)
    {
      const int v = c.otherVertex(c.vertexEdges[j], b);
      if (loop[v] >= 0 || tried[v])
      {
        continue;
      }
      tried[v] = 1;
      int which = -2;
      bool fan = true;
      for (int k = c.vertexEdgeOffsets[v]; k < c.vertexEdgeOffsets[v + 1] && fan; ++k)
      {
        const int w = c.otherVertex(c.vertexEdges[k], v);
        fan = loop[w] >= 0 && (which == -2 || loop[w] == which);
        which = loop[w];
      }
      if (!fan)
      {
        continue;
      }
      // The ring of v: its edges between neighbours; exactly one may be interior.
      int interior = 0;
      bool free = true;
      for (int k = c.vertexFaceOffsets[v]; k < c.vertexFaceOffsets[v + 1]; ++k)
      {
        const int f = c.vertexFaces[k];
        const int corner = cornerOf(mesh.F, f, v);
        interior += !c.isBoundaryEdge(c.faceEdges[f][(corner + 1) % 3]);
        for (int i = 0; i < 3; ++i)
        {
          free = free && !touched[mesh.F(f, i)];
        }
      }
      if (interior != 1 || !free)
      {
        continue; // a fan spanning two arcs of the boundary would pinch it when cut
      }
      for (int k = c.vertexFaceOffsets[v]; k < c.vertexFaceOffsets[v + 1]; ++k)
      {
        const int f = c.vertexFaces[k];
        faces.push_back(f);
        for (int i = 0; i < 3; ++i)
        {
          touched[mesh.F(f, i)] = 1;
        }
      }
      ++fans;
    }
  }
  return faces;
}

DerivedMesh trimBoundaryFans(const TriangleMesh& mesh, int& trimmed)
{
  const std::vector<int> faces = boundaryFanFaces(mesh, buildConnectivity(mesh), trimmed);
  std::vector<char> keep(mesh.faceCount(), 1);
  for (int f : faces)
  {
    keep[f] = 0;
  }
  return extractFaces(mesh, keep);
}

} // namespace tubular
