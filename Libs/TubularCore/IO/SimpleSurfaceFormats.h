#pragma once

// STL and OBJ, read and written without VTK's readers so that truncated or malformed files are
// reported precisely. Internal to IO/.

#include "IO/CoordinateSystem.h"
#include "Mesh/TriangleMesh.h"

#include <string>

namespace tubular::detail
{

/// A mesh read from a file, in the file's own coordinates, and the header text found.
struct RawSurface
{
  TriangleMesh mesh;
  std::string header;
};

/// Binary or ASCII STL. Throws InvalidInputError(message without the file name).
RawSurface readStl(const std::string& path);
/// The bytes of a binary STL file with `header` in its 80-byte header.
std::string encodeStl(const TriangleMesh& mesh, const std::string& header);

/// Wavefront OBJ: v and f records (polygons fan-triangulated), '#' comments as header.
RawSurface readObj(const std::string& path);
/// The text of an OBJ file with `comment` on its first line.
std::string encodeObj(const TriangleMesh& mesh, const std::string& comment);

} // namespace tubular::detail
