#pragma once

// Binary voxel masks as plain buffers: what the ITK steps (MaskFilters) and the plain steps
// (this header) pass between them. Includes neither ITK nor Eigen nor VTK.

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace tubular
{

/// A binary mask on a box of an image grid: mask voxel (i, j, k) is image voxel
/// offset + (i, j, k). The box may reach outside the image (padding).
struct VoxelMask
{
  std::array<int, 3> size{};
  std::array<int, 3> offset{};
  std::vector<std::uint8_t> voxels; // 0 or 1, i fastest

  VoxelMask() = default;
  VoxelMask(const std::array<int, 3>& boxSize, const std::array<int, 3>& boxOffset)
      : size(boxSize), offset(boxOffset),
        voxels(static_cast<size_t>(boxSize[0]) * boxSize[1] * boxSize[2], 0)
  {
  }

  size_t index(int i, int j, int k) const
  {
    return static_cast<size_t>(i) + static_cast<size_t>(size[0]) *
                                        (static_cast<size_t>(j) + static_cast<size_t>(size[1]) * k);
  }
  std::uint8_t at(int i, int j, int k) const { return voxels[index(i, j, k)]; }
  bool inside(int i, int j, int k) const
  {
    return i >= 0 && j >= 0 && k >= 0 && i < size[0] && j < size[1] && k < size[2];
  }
  size_t count() const;
};

/// Calls fn(index) once for every voxel of the box's outer layer.
template <typename Function>
void forEachBorderVoxel(const VoxelMask& mask, Function fn)
{
  const int sx = mask.size[0], sy = mask.size[1], sz = mask.size[2];
  for (int k = 0; k < sz; ++k)
  {
    for (int j = 0; j < sy; ++j)
    {
      if (k == 0 || j == 0 || k == sz - 1 || j == sy - 1)
      {
        for (int i = 0; i < sx; ++i)
        {
          fn(mask.index(i, j, k));
        }
      }
      else if (sx > 0)
      {
        fn(mask.index(0, j, k));
        if (sx > 1)
        {
          fn(mask.index(sx - 1, j, k));
        }
      }
    }
  }
}

/// The voxels of value `value` (0 or 1) that the box's outer layer reaches through face
/// neighbours of that value (#voxels, 1 where reached). A scanline flood: it visits runs along
/// the rows, not single voxels, so reaching the air around a body costs little.
std::vector<std::uint8_t> reachedFromBorder(const VoxelMask& mask, std::uint8_t value);

/// The smallest box holding every set voxel, widened by `margin` voxels on each side (which
/// pads the mask with zeros where the box leaves the original one). An empty mask stays empty.
VoxelMask cropToContent(const VoxelMask& mask, int margin);

/// Which way makeManifold resolves a place where the mask's boundary would not be a manifold.
enum class ManifoldRepair
{
  Fill, // add voxels: parts touching only along an edge or at a corner become face-connected
  Carve // remove voxels: such parts are separated
};

/// Changes the mask until no 2 x 2 face of voxels holds a diagonal pair alone and no 2 x 2 x 2
/// cube holds two opposite corners alone (set or unset). Every marching-cubes case is then
/// unambiguous, so the extracted boundary is a closed 2-manifold whose pieces are exactly the
/// mask's 6-connected components (and their cavities), whatever case table an implementation
/// uses: parts that touch only along an edge or at a corner (26- but not 6-connected) are joined
/// (Fill) or separated (Carve) on purpose instead of by the table. Fill never sets the outermost
/// layer of the box, so a mask with one voxel of empty margin keeps a closed boundary. Returns
/// the number of voxels changed.
size_t makeManifold(VoxelMask& mask, ManifoldRepair repair);

/// Counts of the configurations makeManifold removes (0 for a manifold-ready mask).
size_t countAmbiguousConfigurations(const VoxelMask& mask);

/// Two set voxels far apart along the mask: the voxel farthest (in 6-connected steps) from an
/// arbitrary voxel, and the voxel farthest from that one. For a tube-like mask these are its
/// two ends. Throws InvalidInputError for an empty mask.
std::array<std::array<int, 3>, 2> farthestVoxelPair(const VoxelMask& mask);

/// The centres of the two end caps of a tube-like mask, in mask voxel coordinates: near each
/// voxel of the farthest pair, the voxels within about four tube radii (the radius estimated from
/// the mask's volume and length) give the tube's local direction (their principal axis), and
/// the middle of those furthest along it is the cap's centre. `axes` is the linear part of the
/// voxel-to-millimetre placement (column-major 3 x 3), so that lengths are physical. Throws
/// InvalidInputError for an empty mask.
std::array<std::array<double, 3>, 2> tubeEndCentres(const VoxelMask& mask,
                                                    const std::array<double, 9>& axes);

} // namespace tubular
