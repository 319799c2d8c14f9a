#pragma once

// The mask steps done by ITK, behind a header that includes no ITK (nor Eigen): connected
// components, cavity filling and morphological closing. Components are 6-connected
// (face neighbours), the connectivity whose boundary marching cubes turns into a manifold.

#include "Segmentation/VoxelMask.h"

#include <cstddef>
#include <vector>

namespace tubular
{

/// Sizes (voxels) of the mask's components, largest first.
std::vector<size_t> componentSizes(const VoxelMask& mask);

/// Clears the components smaller than `minimumVoxels`; returns how many were removed.
size_t removeSmallComponents(VoxelMask& mask, size_t minimumVoxels);

/// What keeping one component left: its size, and how many components there were.
struct KeptComponent
{
  size_t voxels = 0;
  size_t components = 0;
};

/// Keeps only the largest component; with `avoidBorder`, the largest of those that do not touch
/// the box's outer layer (air around a body touches the border, a lumen inside does not).
/// Labels the mask once. voxels is 0 when no component qualifies (the mask is then cleared).
KeptComponent keepLargestComponent(VoxelMask& mask, bool avoidBorder = false);

/// Keeps the largest component that does not touch the box's outer layer and every other such
/// component of at least `minimumVoxels` (the air segments of a colon that has collapsed in
/// places). `sizes` receives the kept components' sizes, largest first.
KeptComponent keepInsideComponents(VoxelMask& mask, size_t minimumVoxels,
                                   std::vector<size_t>& sizes);

/// Keeps only the component holding mask voxel `voxel`; voxels is 0 when the voxel is not set
/// (the mask is then left as it was).
KeptComponent keepComponentAt(VoxelMask& mask, const std::array<int, 3>& voxel);

/// Sets every unset region that does not reach the box's outer layer (holes inside the object);
/// returns the number of voxels set.
size_t fillCavities(VoxelMask& mask);

/// `iterations` dilations then as many erosions, each by the six face neighbours (a closing that
/// bridges gaps up to 2 x iterations voxels wide). The mask needs `iterations` + 1 voxels of
/// empty margin, which cropToContent gives.
void closeMask(VoxelMask& mask, int iterations);

} // namespace tubular
