#pragma once

#include <string>

namespace tubular
{

/// Anatomical coordinate convention of a file. The scene is RAS; files are LPS unless they
/// say otherwise (the convention of 3D Slicer).
enum class CoordinateSystem
{
  LPS,
  RAS,
};

inline const char* coordinateSystemName(CoordinateSystem space)
{
  return space == CoordinateSystem::RAS ? "RAS" : "LPS";
}

/// Finds "SPACE=RAS" or "SPACE=LPS" in a header or comment; returns false when neither is found.
inline bool findSpaceTag(const std::string& text, CoordinateSystem& space)
{
  if (text.find("SPACE=RAS") != std::string::npos)
  {
    space = CoordinateSystem::RAS;
    return true;
  }
  if (text.find("SPACE=LPS") != std::string::npos)
  {
    space = CoordinateSystem::LPS;
    return true;
  }
  return false;
}

} // namespace tubular
