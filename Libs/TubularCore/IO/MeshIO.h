#pragma once

#include "IO/CoordinateSystem.h"

#include <vtkSmartPointer.h>

#include <string>
#include <vector>

class vtkPolyData;

namespace tubular
{

/// What reading a surface file found out about it.
struct SurfaceFileInfo
{
  CoordinateSystem space = CoordinateSystem::LPS;
  /// False when the file carried no SPACE tag and LPS was assumed.
  bool spaceTagFound = false;
  /// Number of duplicated vertices merged (STL files repeat each corner).
  int mergedVertexCount = 0;
};

/// Extensions readSurface() and writeSurface() accept: .vtk .vtp .stl .ply .obj.
std::vector<std::string> surfaceFileExtensions();

/// Reads a triangle surface into RAS millimetres, honouring a SPACE=LPS/RAS tag (LPS when
/// absent). Polygons are triangulated, lines and points dropped, duplicated STL vertices merged.
/// Throws InvalidInputError naming the file and the problem (missing, unknown extension,
/// truncated, not a surface, empty).
vtkSmartPointer<vtkPolyData> readSurface(const std::string& path, SurfaceFileInfo* info = nullptr);

/// Writes a surface given in RAS to `path` in the coordinate system `space`, recording it with
/// a SPACE tag as Slicer does. Point, cell and field data are kept where the format can hold
/// them (.vtk, .vtp, .ply). The file is written to a temporary name and renamed, so a failure
/// leaves no partial file. Throws InvalidInputError for an unknown extension or a write error.
void writeSurface(vtkPolyData* surface, const std::string& path,
                  CoordinateSystem space = CoordinateSystem::LPS);

/// Lower-case extension of a path including the dot (".vtp"), or "".
std::string fileExtension(const std::string& path);

} // namespace tubular
