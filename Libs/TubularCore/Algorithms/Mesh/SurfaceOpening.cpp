#include "Mesh/SurfaceOpening.h"

#include "Core/Errors.h"
#include "Mesh/MeshConnectivity.h"
#include "Mesh/MeshGeometry.h"
#include "Mesh/MeshTopology.h"
#include "Mesh/ShortestPath.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>

namespace tubular
{

namespace
{

int nearestVertex(const TriangleMesh& mesh, const Eigen::Vector3d& point)
{
  Eigen::Index best = 0;
  (mesh.V.rowwise() - point.transpose()).rowwise().squaredNorm().minCoeff(&best);
  return static_cast<int>(best);
}

// Number of fans the kept faces around v form (joined through edges at v with two kept faces).
int keptFanCount(const MeshConnectivity& c, const std::vector<char>& keep, int v)
{
  std::vector<int> faces;
  for (int i = c.vertexFaceOffsets[v]; i < c.vertexFaceOffsets[v + 1]; ++i)
  {
    if (keep[c.vertexFaces[i]])
    {
      faces.push_back(c.vertexFaces[i]);
    }
  }
  if (faces.size() < 2)
  {
    return static_cast<int>(faces.size());
  }
  std::vector<int> parent(faces.size());
  std::iota(parent.begin(), parent.end(), 0);
  const auto root = [&](int x)
  {
    while (parent[x] != x)
    {
      x = parent[x];
    }
    return x;
  };
  for (int k = c.vertexEdgeOffsets[v]; k < c.vertexEdgeOffsets[v + 1]; ++k)
  {
    const int e = c.vertexEdges[k];
    if (c.edgeFaceCount[e] != 2 || !keep[c.edgeFaces[e][0]] || !keep[c.edgeFaces[e][1]])
    {
      continue;
    }
    const auto ia = std::find(faces.begin(), faces.end(), c.edgeFaces[e][0]) - faces.begin();
    const auto ib = std::find(faces.begin(), faces.end(), c.edgeFaces[e][1]) - faces.begin();
    parent[root(static_cast<int>(ia))] = root(static_cast<int>(ib));
  }
  int fans = 0;
  for (size_t i = 0; i < faces.size(); ++i)
  {
    fans += root(static_cast<int>(i)) == static_cast<int>(i);
  }
  return fans;
}

// Keeps only the largest edge-connected piece of the kept faces.
void keepLargestPiece(const MeshConnectivity& c, std::vector<char>& keep)
{
  const int m = static_cast<int>(keep.size());
  std::vector<int> piece(m, -1);
  std::vector<int> sizes;
  for (int seed = 0; seed < m; ++seed)
  {
    if (!keep[seed] || piece[seed] >= 0)
    {
      continue;
    }
    const int id = static_cast<int>(sizes.size());
    sizes.push_back(0);
    std::vector<int> stack = {seed};
    piece[seed] = id;
    while (!stack.empty())
    {
      const int f = stack.back();
      stack.pop_back();
      ++sizes[id];
      for (int k = 0; k < 3; ++k)
      {
        const int g = c.otherFace(c.faceEdges[f][k], f);
        if (g >= 0 && keep[g] && piece[g] < 0)
        {
          piece[g] = id;
          stack.push_back(g);
        }
      }
    }
  }
  const int largest =
      static_cast<int>(std::max_element(sizes.begin(), sizes.end()) - sizes.begin());
  for (int f = 0; f < m; ++f)
  {
    if (keep[f] && piece[f] != largest)
    {
      keep[f] = 0;
    }
  }
}

std::string formatPoint(const Eigen::Vector3d& p)
{
  std::ostringstream out;
  out.precision(4);
  out << "(" << p.x() << ", " << p.y() << ", " << p.z() << ")";
  return out.str();
}

} // namespace

DerivedMesh keepOneSheet(const TriangleMesh& mesh, const MeshConnectivity& c,
                         std::vector<char> keep)
{
  // Remove faces at vertices where two sheets would touch, until none is left.
  for (bool changed = true; changed;)
  {
    changed = false;
    for (int v = 0; v < mesh.vertexCount(); ++v)
    {
      if (keptFanCount(c, keep, v) > 1)
      {
        for (int i = c.vertexFaceOffsets[v]; i < c.vertexFaceOffsets[v + 1]; ++i)
        {
          keep[c.vertexFaces[i]] = 0;
        }
        changed = true;
      }
    }
    keepLargestPiece(c, keep);
  }
  return extractFaces(mesh, keep);
}

OpenedSurface openClosedSurface(const TriangleMesh& mesh, const OpeningOptions& options)
{
  const MeshConnectivity c = buildConnectivity(mesh);
  const TopologyReport report = analyzeTopology(mesh, c);
  if (!report.isCleanManifold() || !report.isClosed() || report.genus != 0)
  {
    std::ostringstream out;
    out << "opening needs one closed genus-0 manifold surface, but this one has "
        << report.componentCount << " components, " << report.boundaryLoopSizes.size()
        << " boundary loops, genus "
        << (report.genus >= 0 ? std::to_string(report.genus) : std::string("undefined")) << ", "
        << report.nonManifoldEdgeCount << " non-manifold edges and " << report.degenerateFaceCount
        << " degenerate triangles";
    throw TopologyError(out.str());
  }
  if (options.radius < 0.0 || !std::isfinite(options.radius))
  {
    throw InvalidInputError("the opening radius must be a positive number of millimetres");
  }

  OpenedSurface result;
  const PrincipalAxes axes = principalAxes(mesh);
  if (options.centres)
  {
    result.centres = *options.centres;
  }
  else
  {
    const Eigen::VectorXd along = (mesh.V.rowwise() - axes.centroid.transpose()) * axes.axes.col(0);
    Eigen::Index low = 0, high = 0;
    along.minCoeff(&low);
    along.maxCoeff(&high);
    result.centres = {mesh.V.row(low).transpose(), mesh.V.row(high).transpose()};
  }
  if (options.radius > 0.0)
  {
    result.radius = options.radius;
  }
  else
  {
    // As small as the map allows: the stretch and conformal maps stay free of flips with an
    // opening of one or two edge rings (a 3 mm opening of a femur of 2.2 mm edges maps with a
    // stretch of 1.055 against 1.053 for 14 mm), and every millimetre taken is joint surface
    // lost to the model. Two mean edge lengths keep a boundary loop of a dozen edges.
    const Eigen::VectorXd along = mesh.V * axes.axes.col(0);
    result.radius =
        std::max(0.01 * (along.maxCoeff() - along.minCoeff()), 2.0 * meanEdgeLength(mesh));
  }

  std::vector<char> keep(mesh.faceCount(), 1);
  std::array<std::vector<char>, 2> removedVertex;
  for (int end = 0; end < 2; ++end)
  {
    const int centre = nearestVertex(mesh, result.centres[end]);
    EdgeDistanceOptions limit;
    limit.maximumDistance = result.radius;
    const EdgeDistanceResult distances = edgeDistances(mesh, c, {centre}, {0.0}, limit);
    removedVertex[end].assign(mesh.vertexCount(), 0);
    for (int v = 0; v < mesh.vertexCount(); ++v)
    {
      removedVertex[end][v] = distances.distance[v] < result.radius || v == centre;
    }
  }
  for (int v = 0; v < mesh.vertexCount(); ++v)
  {
    if (removedVertex[0][v] && removedVertex[1][v])
    {
      throw TopologyError("the openings around " + formatPoint(result.centres[0]) + " and " +
                          formatPoint(result.centres[1]) + " overlap with radius " +
                          std::to_string(result.radius) + " mm; choose a smaller radius");
    }
  }
  for (int f = 0; f < mesh.faceCount(); ++f)
  {
    for (int k = 0; k < 3; ++k)
    {
      const int v = mesh.F(f, k);
      if (removedVertex[0][v] || removedVertex[1][v])
      {
        keep[f] = 0;
      }
    }
  }

  result.surface = keepOneSheet(mesh, c, std::move(keep));
  const TopologyReport opened = analyzeTopology(result.surface.mesh);
  if (opened.boundaryLoopSizes.size() != 2 || opened.genus != 0 || !opened.isCleanManifold())
  {
    throw TopologyError("opening the surface at " + formatPoint(result.centres[0]) + " and " +
                        formatPoint(result.centres[1]) + " gave " +
                        std::to_string(opened.boundaryLoopSizes.size()) +
                        " boundary loops instead of 2; choose other points or radius");
  }
  return result;
}

} // namespace tubular
