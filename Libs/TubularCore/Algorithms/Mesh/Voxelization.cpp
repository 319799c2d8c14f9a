#include "Mesh/Voxelization.h"

#include "Core/Errors.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace tubular
{

VoxelGrid voxelizeClosedSurface(const TriangleMesh& mesh, double spacing, int margin,
                                std::size_t maxVoxels)
{
  if (!(spacing > 0.0) || !std::isfinite(spacing) || mesh.faceCount() == 0)
  {
    throw InvalidInputError("voxelizing a surface needs faces and a positive voxel size");
  }
  const Eigen::Vector3d low = mesh.V.colwise().minCoeff().transpose();
  const Eigen::Vector3d high = mesh.V.colwise().maxCoeff().transpose();
  VoxelGrid grid;
  grid.spacing = spacing;
  grid.origin = low - Eigen::Vector3d::Constant(margin * spacing);
  double voxels = 1.0;
  for (int d = 0; d < 3; ++d)
  {
    grid.size[d] = static_cast<int>(std::ceil((high[d] - low[d]) / spacing)) + 2 * margin + 1;
    voxels *= grid.size[d];
  }
  if (voxels > static_cast<double>(maxVoxels))
  {
    throw InvalidInputError("voxelizing the surface at " + std::to_string(spacing) +
                            " mm would need " + std::to_string(static_cast<long long>(voxels)) +
                            " voxels; use a larger voxel size");
  }
  const int nx = grid.size[0], ny = grid.size[1], nz = grid.size[2];
  grid.inside.assign(static_cast<size_t>(nx) * ny * nz, 0);
  // Columns (i, j) that each face's xy box covers.
  std::vector<std::vector<int>> columns(static_cast<size_t>(nx) * ny);
  for (int f = 0; f < mesh.faceCount(); ++f)
  {
    double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
    for (int k = 0; k < 3; ++k)
    {
      const auto p = mesh.V.row(mesh.F(f, k));
      x0 = std::min(x0, p(0));
      x1 = std::max(x1, p(0));
      y0 = std::min(y0, p(1));
      y1 = std::max(y1, p(1));
    }
    const int i0 = std::max(0, static_cast<int>(std::floor((x0 - grid.origin(0)) / spacing)));
    const int i1 = std::min(nx - 1, static_cast<int>(std::ceil((x1 - grid.origin(0)) / spacing)));
    const int j0 = std::max(0, static_cast<int>(std::floor((y0 - grid.origin(1)) / spacing)));
    const int j1 = std::min(ny - 1, static_cast<int>(std::ceil((y1 - grid.origin(1)) / spacing)));
    for (int j = j0; j <= j1; ++j)
    {
      for (int i = i0; i <= i1; ++i)
      {
        columns[static_cast<size_t>(j) * nx + i].push_back(f);
      }
    }
  }
  // A ray slightly off the voxel centres' lattice, so that it never runs through a vertex or an
  // edge of a surface built on the same lattice.
  const double jitterX = 1.37e-4 * spacing, jitterY = 2.91e-4 * spacing;
  std::vector<double> crossings;
  for (int j = 0; j < ny; ++j)
  {
    for (int i = 0; i < nx; ++i)
    {
      const double x = grid.origin(0) + i * spacing + jitterX,
                   y = grid.origin(1) + j * spacing + jitterY;
      crossings.clear();
      for (int f : columns[static_cast<size_t>(j) * nx + i])
      {
        const Eigen::Vector3d a = mesh.V.row(mesh.F(f, 0)), b = mesh.V.row(mesh.F(f, 1)),
                              c = mesh.V.row(mesh.F(f, 2));
        // Barycentric coordinates of (x, y) in the face's projection.
        const double det = (b(0) - a(0)) * (c(1) - a(1)) - (c(0) - a(0)) * (b(1) - a(1));
        if (std::abs(det) < 1e-300)
        {
          continue;
        }
        const double s = ((x - a(0)) * (c(1) - a(1)) - (c(0) - a(0)) * (y - a(1))) / det;
        const double t = ((b(0) - a(0)) * (y - a(1)) - (x - a(0)) * (b(1) - a(1))) / det;
        if (s < 0.0 || t < 0.0 || s + t > 1.0)
        {
          continue;
        }
        crossings.push_back(a(2) + s * (b(2) - a(2)) + t * (c(2) - a(2)));
      }
      std::sort(crossings.begin(), crossings.end());
      for (size_t c = 0; c + 1 < crossings.size(); c += 2)
      {
        const int k0 =
            std::max(0, static_cast<int>(std::ceil((crossings[c] - grid.origin(2)) / spacing)));
        const int k1 = std::min(
            nz - 1, static_cast<int>(std::floor((crossings[c + 1] - grid.origin(2)) / spacing)));
        for (int k = k0; k <= k1; ++k)
        {
          grid.inside[i + static_cast<size_t>(nx) * (j + static_cast<size_t>(ny) * k)] = 1;
        }
      }
    }
  }
  return grid;
}

} // namespace tubular
