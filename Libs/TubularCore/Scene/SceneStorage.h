#pragma once

#include <vtkSmartPointer.h>

#include <functional>
#include <string>

class vtkTubularNode;
class vtkTubularScene;

namespace tubular
{

/// Version of the scene file format this build writes; it reads this one and older ones.
constexpr int kSceneFormatVersion = 1;
/// Name of the scene file inside a scene folder.
constexpr const char* kSceneFileName = "scene.xml";

/// A new, empty node for a scene-file element name ("Model", "Volume", "LabelMap", "Markups",
/// "Table", "Parameter", "ShapeModel", "PlateSet"); nullptr for an unknown name.
vtkSmartPointer<vtkTubularNode> createNodeForTag(const std::string& tag);

/// The data-file extension of a node (".vtp", ".nrrd", ".mrk.json", ".csv"), or "" for a node
/// whose content lives in the scene file itself (Parameter).
std::string storageExtension(vtkTubularNode* node);

/// Writes / reads a node's data in the format its extension names (surfaces in LPS with the
/// SPACE tag, images as NRRD in LPS, markups as .mrk.json or .fcsv, tables as CSV; for tables,
/// `columnTypes` carries the column types separated by ';'). Throw InvalidInputError.
void writeNodeData(vtkTubularNode* node, const std::string& path);
void readNodeData(vtkTubularNode* node, const std::string& path,
                  const std::string& columnTypes = "");
/// The column types of a table node, separated by ';' ("" for other nodes).
std::string columnTypesOf(vtkTubularNode* node);

/// Saves the scene into `folder`: the scene file plus one data file per node. `folder` may be
/// new, empty, or a scene folder written before; anything else (a file, a folder of other
/// files) is refused and left as it is. The new folder is assembled beside the old one and
/// swapped in, so a failed save leaves the previous scene intact, and a save interrupted
/// between the two renames of the swap is repaired by the next save or load of the folder.
/// Throws InvalidInputError.
void saveScene(vtkTubularScene* scene, const std::string& folder);

/// Loads a scene folder into `scene`, replacing what it holds (node IDs are kept). Validates the
/// whole folder before touching the scene: an unreadable or newer scene file, a data file that
/// is missing or lies outside the folder, or a reference to a missing node leaves the scene as
/// it was. Throws InvalidInputError.
void loadScene(vtkTubularScene* scene, const std::string& folder);

namespace detail
{
/// For tests of interrupted saves: called between the two renames of the swap.
void setAfterFirstSceneRenameHook(std::function<void()> hook);
} // namespace detail

} // namespace tubular
