#pragma once

// From a voxel mask to a surface, with VTK. Includes neither ITK nor Eigen.

#include "Segmentation/VoxelMask.h"

#include <vtkSmartPointer.h>

class vtkMatrix4x4;
class vtkPolyData;

namespace tubular
{

/// Marching cubes of a mask: a vertex halfway along every voxel edge between a set and an unset
/// voxel, placed in RAS by `ijkToRas` (the placement of the image the mask's offset refers to).
/// Triangles are wound so that normals point out of the mask, also when the matrix mirrors
/// (negative determinant). A mask with a voxel of empty margin and no ambiguous configuration
/// (makeManifold) gives a closed manifold.
vtkSmartPointer<vtkPolyData> extractMaskSurface(const VoxelMask& mask, vtkMatrix4x4* ijkToRas);

/// Windowed-sinc smoothing that keeps the volume and the topology; `strength` in (0, 1] as 3D
/// Slicer's smoothing factor (pass band 10^(-4 strength), 20 + 40 strength iterations).
vtkSmartPointer<vtkPolyData> smoothSurface(vtkPolyData* surface, double strength);

} // namespace tubular
