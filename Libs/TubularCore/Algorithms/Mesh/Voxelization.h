#pragma once

// The inside of a closed surface on a voxel grid, by the parity of ray crossings. Used to repair
// segmentations whose surface has small handles: voxelize, then extract again.

#include "Mesh/TriangleMesh.h"

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <vector>

namespace tubular
{

struct VoxelGrid
{
  std::array<int, 3> size{};
  Eigen::Vector3d origin = Eigen::Vector3d::Zero(); // centre of voxel (0, 0, 0)
  double spacing = 1.0;
  std::vector<std::uint8_t> inside; // i fastest
};

/// Voxels (of size `spacing`, with `margin` empty voxels around the surface's box) whose centre
/// lies inside the closed surface: an odd number of crossings above it along +z. Throws
/// InvalidInputError for a bad spacing or a grid of more than `maxVoxels`.
VoxelGrid voxelizeClosedSurface(const TriangleMesh& mesh, double spacing, int margin = 3,
                                std::size_t maxVoxels = 400000000);

} // namespace tubular
