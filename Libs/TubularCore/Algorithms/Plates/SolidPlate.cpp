#include "Plates/SolidPlate.h"

#include "Core/Errors.h"
#include "Mesh/MeshConnectivity.h"
#include "Mesh/MeshTopology.h"

#include <Eigen/Geometry>

#include <array>
#include <cmath>
#include <string>
#include <vector>

namespace tubular::plates
{

TriangleMesh solidPlate(const TriangleMesh& patch, double gap, double thickness)
{
  if (!(thickness > 0.0) || !std::isfinite(thickness))
  {
    throw InvalidInputError("the plate thickness must be positive (mm)");
  }
  if (!(gap >= 0.0) || !std::isfinite(gap))
  {
    throw InvalidInputError("the gap between bone and plate must be zero or positive (mm)");
  }
  const TopologyReport topology = analyzeTopology(patch);
  if (!topology.isCleanManifold() || topology.isClosed())
  {
    throw InvalidInputError(
        "the plate template must be one manifold patch with a border (" +
        std::to_string(topology.componentCount) + " components, " +
        std::to_string(topology.nonManifoldEdgeCount + topology.nonManifoldVertexCount) +
        " non-manifold elements, " + std::to_string(topology.boundaryLoopSizes.size()) +
        " borders)");
  }
  const int n = patch.vertexCount(), nf = patch.faceCount();
  Eigen::MatrixXd normals = Eigen::MatrixXd::Zero(n, 3);
  for (int f = 0; f < nf; ++f)
  {
    const Eigen::Vector3d a = patch.V.row(patch.F(f, 0)), b = patch.V.row(patch.F(f, 1)),
                          c = patch.V.row(patch.F(f, 2));
    const Eigen::Vector3d areaNormal = 0.5 * (b - a).cross(c - a); // length = area
    for (int k = 0; k < 3; ++k)
    {
      normals.row(patch.F(f, k)) += areaNormal.transpose();
    }
  }
  for (int v = 0; v < n; ++v)
  {
    const double length = normals.row(v).norm();
    if (!(length > 0.0))
    {
      throw InvalidInputError("the plate template has a vertex without a normal (vertex " +
                              std::to_string(v) + ")");
    }
    normals.row(v) /= length;
  }
  TriangleMesh solid;
  solid.V.resize(2 * n, 3);
  solid.V.topRows(n) = patch.V + gap * normals;                  // the side on the bone
  solid.V.bottomRows(n) = patch.V + (gap + thickness) * normals; // the outer side
  // Border edges in the direction their face traverses them.
  std::vector<std::array<int, 2>> border;
  const MeshConnectivity connectivity = buildConnectivity(patch);
  for (int f = 0; f < nf; ++f)
  {
    for (int k = 0; k < 3; ++k)
    {
      const int a = patch.F(f, k), b = patch.F(f, (k + 1) % 3);
      if (connectivity.isBoundaryEdge(connectivity.findEdge(a, b)))
      {
        border.push_back({a, b});
      }
    }
  }
  solid.F.resize(2 * nf + 2 * static_cast<int>(border.size()), 3);
  int row = 0;
  for (int f = 0; f < nf; ++f)
  {
    // The outer side keeps the template's orientation; the bone side faces the bone.
    solid.F.row(row++) << patch.F(f, 0) + n, patch.F(f, 1) + n, patch.F(f, 2) + n;
    solid.F.row(row++) << patch.F(f, 0), patch.F(f, 2), patch.F(f, 1);
  }
  for (const auto& [a, b] : border)
  {
    // The face lies left of a -> b seen from its normal: the wall faces right, outward.
    solid.F.row(row++) << a, b, b + n;
    solid.F.row(row++) << a, b + n, a + n;
  }
  return solid;
}

double enclosedVolume(const TriangleMesh& mesh)
{
  double volume = 0.0;
  for (int f = 0; f < mesh.faceCount(); ++f)
  {
    const Eigen::Vector3d a = mesh.V.row(mesh.F(f, 0)), b = mesh.V.row(mesh.F(f, 1)),
                          c = mesh.V.row(mesh.F(f, 2));
    volume += a.dot(b.cross(c)) / 6.0;
  }
  return volume;
}

} // namespace tubular::plates
