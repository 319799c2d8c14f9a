#pragma once

#include <vtkSmartPointer.h>

class vtkImageData;
class vtkPolyData;

namespace tubular
{

/// A copy of a parameterized model for display: vertices of triangles that straddle the
/// angle's jump from 2*pi to 0 are duplicated so each triangle gets continuous texture
/// coordinates (angle / 2*pi, axial / 2*pi), point normals are computed on the undivided
/// surface (so the duplicates shade alike), and the cylindrical coordinates follow. With a
/// repeating texture any VTK viewer shows iso-parametric lines without a zipper along the seam.
/// Throws InvalidInputError when the model carries no cylindrical coordinates.
vtkSmartPointer<vtkPolyData> texturedDisplayCopy(vtkPolyData* parameterized);

/// A square RGB texture tile with `lines` blue iso-angle lines (constant s) and `lines` red
/// iso-axial lines (constant t) on a light background, for use with repeat and mipmaps.
vtkSmartPointer<vtkImageData> isoLineTexture(int lines = 24, int size = 1024);

} // namespace tubular
