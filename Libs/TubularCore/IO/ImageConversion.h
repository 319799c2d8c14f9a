#pragma once

#include "Phantoms/CTPhantoms.h"

#include <vtkSmartPointer.h>

class vtkImageData;
class vtkMatrix4x4;

namespace tubular
{

/// The image as vtkImageData (int16, origin 0, spacing 1) with its placement in `ijkToRas`.
vtkSmartPointer<vtkImageData> toImageData(const phantoms::VoxelImage& image,
                                          vtkMatrix4x4* ijkToRas);

} // namespace tubular
