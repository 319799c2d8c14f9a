#pragma once

#include "IO/CoordinateSystem.h"

#include <vtkSmartPointer.h>

#include <string>

class vtkTubularMarkupsNode;

namespace tubular
{

/// The schema URL written into markups files (Slicer's markups schema v1.0.3).
constexpr const char* kMarkupsSchema =
    "https://raw.githubusercontent.com/slicer/slicer/master/Modules/Loadable/Markups/Resources/"
    "Schema/markups-schema-v1.0.3.json#";

/// Writes the node as Slicer markups JSON (.mrk.json) with control points in `space` (the node
/// holds RAS). Atomic; throws InvalidInputError when the file cannot be written.
void writeMarkups(vtkTubularMarkupsNode* node, const std::string& path,
                  CoordinateSystem space = CoordinateSystem::LPS);

/// Reads the first markup of a Slicer markups JSON file (.mrk.json), or a legacy fiducial list
/// (.fcsv), into a new node (RAS). Throws InvalidInputError naming the file when it is missing,
/// malformed, or not a markups file.
vtkSmartPointer<vtkTubularMarkupsNode> readMarkups(const std::string& path);

} // namespace tubular
