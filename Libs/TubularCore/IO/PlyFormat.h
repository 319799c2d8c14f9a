#pragma once

// PLY (.ply) read without vtkPLYReader, which crashes on truncated files and on faces that
// refer to missing vertices. Internal to IO/.

#include <vtkSmartPointer.h>

#include <string>

class vtkPolyData;

namespace tubular::detail
{

/// Parses an ASCII or binary (little- or big-endian) PLY file: the vertex element's x, y, z,
/// its normals (nx, ny, nz), colours (red, green, blue[, alpha] as the point array "RGB" or
/// "RGBA") and texture coordinates (u, v / s, t / texture_u, texture_v), and the face element's
/// vertex index lists as polygons; other elements and properties are skipped. Every count is
/// checked against the bytes left before anything is allocated, and every index against the
/// vertex count. `header` receives the comment and obj_info lines. Throws InvalidInputError
/// (without the file name).
vtkSmartPointer<vtkPolyData> parsePly(const std::string& bytes, std::string* header);

/// The bytes of a binary little-endian PLY file of the surface's points (double precision),
/// their normals and texture coordinates when it has them, and its polygons; `comment` goes
/// into the header.
std::string encodePly(vtkPolyData* surface, const std::string& comment);

} // namespace tubular::detail
