#pragma once

// VTK's legacy format (.vtk), POLYDATA datasets, read without vtkPolyDataReader, which crashes
// on truncated binary files. Internal to IO/.

#include <vtkSmartPointer.h>

#include <string>

class vtkPolyData;

namespace tubular::detail
{

/// What a legacy file held besides its data.
struct LegacyVtkHeader
{
  std::string title; // the second line, where Slicer writes "SPACE=..."
  int majorVersion = 0;
};

/// Parses a legacy VTK file (ASCII or BINARY, format versions up to 5.1) holding a POLYDATA
/// dataset: points, vertices, lines, polygons and triangle strips (both the counted and the
/// OFFSETS/CONNECTIVITY cell layouts), point, cell and field data (scalars, colour scalars,
/// vectors, normals, texture coordinates, tensors, global and pedigree ids, field arrays of
/// every numeric type and strings); lookup tables and METADATA blocks are skipped. Every count
/// is checked against the bytes left before anything is allocated, and every cell's point ids
/// against the number of points. Throws InvalidInputError (without the file name).
vtkSmartPointer<vtkPolyData> parseLegacyVtk(const std::string& bytes, LegacyVtkHeader* header);

} // namespace tubular::detail
