#pragma once

#include <vtkSmartPointer.h>

#include <string>

class vtkImageData;
class vtkMatrix4x4;

namespace tubular
{

/// Writes a scalar image as NRRD (raw encoding, little endian) with its IJK-to-RAS placement
/// recorded in LPS space fields, as Slicer writes volumes. Atomic. Throws InvalidInputError
/// for a multi-component image, an unsupported scalar type or an unwritable file.
void writeNrrd(vtkImageData* image, vtkMatrix4x4* ijkToRas, const std::string& path);

/// Reads a 3D NRRD written with raw encoding (what writeNrrd produces; other encodings are
/// read through ITK). `ijkToRas` receives the placement. Throws InvalidInputError naming the file.
vtkSmartPointer<vtkImageData> readNrrd(const std::string& path, vtkMatrix4x4* ijkToRas);

} // namespace tubular
