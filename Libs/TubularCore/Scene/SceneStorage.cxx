#include "Scene/SceneStorage.h"

#include "Core/Errors.h"
#include "IO/MarkupsIO.h"
#include "IO/MeshIO.h"
#include "IO/NrrdIO.h"
#include "IO/TableIO.h"
#include "IO/VtkErrorCollector.h"
#include "Scene/vtkTubularLabelMapNode.h"
#include "Scene/vtkTubularMarkupsNode.h"
#include "Scene/vtkTubularModelNode.h"
#include "Scene/vtkTubularParameterNode.h"
#include "Scene/vtkTubularPlateSetNode.h"
#include "Scene/vtkTubularScene.h"
#include "Scene/vtkTubularShapeModelNode.h"
#include "Scene/vtkTubularTableNode.h"
#include "Scene/vtkTubularVolumeNode.h"

#include <vtkImageData.h>
#include <vtkMatrix4x4.h>
#include <vtkNew.h>
#include <vtkPolyData.h>
#include <vtkTable.h>
#include <vtkXMLDataElement.h>
#include <vtkXMLDataParser.h>
#include <vtkXMLUtilities.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>
#include <unistd.h>

namespace tubular
{

namespace fs = std::filesystem;

namespace
{

bool endsWith(const std::string& text, const std::string& suffix)
{
  return text.size() >= suffix.size() &&
         text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// A storage name must be a plain file name inside the scene folder.
bool isSafeFileName(const std::string& name)
{
  return !name.empty() && name != "." && name != ".." && name.find('/') == std::string::npos &&
         name.find('\\') == std::string::npos && name.find('\0') == std::string::npos;
}

std::vector<std::string> split(const std::string& text, char separator)
{
  std::vector<std::string> parts;
  std::stringstream in(text);
  std::string part;
  while (std::getline(in, part, separator))
  {
    parts.push_back(part);
  }
  return parts;
}

vtkSmartPointer<vtkXMLDataElement> child(const char* name)
{
  auto element = vtkSmartPointer<vtkXMLDataElement>::New();
  element->SetName(name);
  return element;
}

} // namespace

vtkSmartPointer<vtkTubularNode> createNodeForTag(const std::string& tag)
{
  static const std::map<std::string, std::function<vtkSmartPointer<vtkTubularNode>()>> factories = {
      {"Model", [] { return vtkSmartPointer<vtkTubularModelNode>::New(); }},
      {"Volume", [] { return vtkSmartPointer<vtkTubularVolumeNode>::New(); }},
      {"LabelMap", [] { return vtkSmartPointer<vtkTubularLabelMapNode>::New(); }},
      {"Markups", [] { return vtkSmartPointer<vtkTubularMarkupsNode>::New(); }},
      {"Table", [] { return vtkSmartPointer<vtkTubularTableNode>::New(); }},
      {"Parameter", [] { return vtkSmartPointer<vtkTubularParameterNode>::New(); }},
      {"ShapeModel", [] { return vtkSmartPointer<vtkTubularShapeModelNode>::New(); }},
      {"PlateSet", [] { return vtkSmartPointer<vtkTubularPlateSetNode>::New(); }},
  };
  const auto found = factories.find(tag);
  return found == factories.end() ? nullptr : found->second();
}

std::string storageExtension(vtkTubularNode* node)
{
  if (vtkTubularModelNode::SafeDownCast(node))
  {
    return ".vtp";
  }
  if (vtkTubularVolumeNode::SafeDownCast(node))
  {
    return ".nrrd";
  }
  if (vtkTubularMarkupsNode::SafeDownCast(node))
  {
    return ".mrk.json";
  }
  if (vtkTubularTableNode::SafeDownCast(node))
  {
    return ".csv";
  }
  return "";
}

std::string columnTypesOf(vtkTubularNode* node)
{
  auto* table = vtkTubularTableNode::SafeDownCast(node);
  if (!table || !table->GetTable())
  {
    return "";
  }
  std::string joined;
  for (const auto& type : tableColumnTypes(table->GetTable()))
  {
    joined += (joined.empty() ? "" : ";") + type;
  }
  return joined;
}

namespace
{

// A node's data go to a file of its kind: refuse a volume under a surface name, say.
void checkDataFileName(vtkTubularNode* node, const std::string& path)
{
  const std::string name = node->GetName() ? node->GetName() : "";
  const std::string kind = node->GetNodeTagName();
  std::vector<std::string> accepted;
  if (vtkTubularModelNode::SafeDownCast(node))
  {
    accepted = surfaceFileExtensions();
  }
  else if (vtkTubularVolumeNode::SafeDownCast(node))
  {
    accepted = {".nrrd"};
  }
  else if (vtkTubularMarkupsNode::SafeDownCast(node))
  {
    accepted = {".mrk.json"};
  }
  else if (vtkTubularTableNode::SafeDownCast(node))
  {
    accepted = {".csv"};
  }
  else
  {
    throw InvalidInputError(kind + " node '" + name +
                            "' has no data of its own to write; save the scene to keep it");
  }
  std::string lowered = path;
  std::transform(lowered.begin(), lowered.end(), lowered.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  for (const std::string& extension : accepted)
  {
    if (endsWith(lowered, extension))
    {
      return;
    }
  }
  std::string list;
  for (const std::string& extension : accepted)
  {
    list += (list.empty() ? "" : " ") + extension;
  }
  throw InvalidInputError("'" + path + "': a " + kind + " node is written as " + list);
}

} // namespace

void writeNodeData(vtkTubularNode* node, const std::string& path)
{
  if (!node)
  {
    throw InvalidInputError("no node to write");
  }
  checkDataFileName(node, path);
  if (auto* model = vtkTubularModelNode::SafeDownCast(node))
  {
    if (!model->GetPolyData())
    {
      throw InvalidInputError(std::string("model '") + node->GetName() +
                              "' has no surface to save");
    }
    writeSurface(model->GetPolyData(), path);
  }
  else if (auto* volume = vtkTubularVolumeNode::SafeDownCast(node))
  {
    vtkNew<vtkMatrix4x4> ijkToRas;
    volume->GetIJKToRASMatrix(ijkToRas);
    writeNrrd(volume->GetImageData(), ijkToRas, path);
  }
  else if (auto* markups = vtkTubularMarkupsNode::SafeDownCast(node))
  {
    writeMarkups(markups, path);
  }
  else if (auto* table = vtkTubularTableNode::SafeDownCast(node))
  {
    writeCsv(table->GetTable(), path);
  }
}

void readNodeData(vtkTubularNode* node, const std::string& path, const std::string& columnTypes)
{
  if (auto* model = vtkTubularModelNode::SafeDownCast(node))
  {
    model->SetAndObservePolyData(readSurface(path));
  }
  else if (auto* volume = vtkTubularVolumeNode::SafeDownCast(node))
  {
    vtkNew<vtkMatrix4x4> ijkToRas;
    volume->SetAndObserveImageData(readNrrd(path, ijkToRas));
    volume->SetIJKToRASMatrix(ijkToRas);
  }
  else if (auto* markups = vtkTubularMarkupsNode::SafeDownCast(node))
  {
    vtkSmartPointer<vtkTubularMarkupsNode> read = readMarkups(path);
    markups->SetMarkupType(read->GetMarkupType());
    markups->RemoveAllControlPoints();
    for (int i = 0; i < read->GetNumberOfControlPoints(); ++i)
    {
      double p[3];
      read->GetNthControlPointPosition(i, p);
      const int added =
          markups->AddControlPoint(p[0], p[1], p[2], read->GetNthControlPointLabel(i));
      markups->SetNthControlPointDescription(added, read->GetNthControlPointDescription(i));
    }
  }
  else if (auto* table = vtkTubularTableNode::SafeDownCast(node))
  {
    table->SetAndObserveTable(
        readCsv(path, columnTypes.empty() ? std::vector<std::string>() : split(columnTypes, ';')));
  }
}

namespace
{

std::function<void()>& afterFirstRenameHook()
{
  static std::function<void()> hook;
  return hook;
}

// The root element of an XML file, or null with the parser's reason in `problem`; the parser's
// errors are collected, not printed.
vtkSmartPointer<vtkXMLDataElement> readXmlFile(const fs::path& file, std::string* problem = nullptr)
{
  vtkNew<vtkXMLDataParser> parser;
  const detail::VtkErrorCollector errors(parser);
  parser->SetFileName(file.string().c_str());
  if (!parser->Parse() || !parser->GetRootElement())
  {
    if (problem)
    {
      *problem = errors.message();
    }
    return nullptr;
  }
  return vtkSmartPointer<vtkXMLDataElement>(parser->GetRootElement());
}

// Whether `folder` holds a scene file written by this project.
bool isSceneFolder(const fs::path& folder)
{
  std::error_code error;
  if (!fs::is_regular_file(folder / kSceneFileName, error))
  {
    return false;
  }
  const vtkSmartPointer<vtkXMLDataElement> root = readXmlFile(folder / kSceneFileName);
  return root && root->GetName() && std::string(root->GetName()) == "TubularScene";
}

// The siblings of `target` named "<target name><tag><pid>", newest first.
std::vector<fs::path> siblingsTagged(const fs::path& target, const std::string& tag)
{
  std::vector<std::pair<fs::file_time_type, fs::path>> found;
  std::error_code error;
  const std::string prefix = target.filename().string() + tag;
  for (const auto& entry : fs::directory_iterator(target.parent_path(), error))
  {
    const std::string name = entry.path().filename().string();
    if (name.rfind(prefix, 0) == 0 && name.size() > prefix.size() &&
        name.find_first_not_of("0123456789", prefix.size()) == std::string::npos)
    {
      found.emplace_back(fs::last_write_time(entry.path(), error), entry.path());
    }
  }
  std::sort(found.begin(), found.end(),
            [](const auto& a, const auto& b) { return a.first > b.first; });
  std::vector<fs::path> paths;
  for (const auto& item : found)
  {
    paths.push_back(item.second);
  }
  return paths;
}

// Whether the process that named a folder "<name><tag><pid>" has ended (so the folder is a
// leftover, not the work of a save still running elsewhere).
bool writerHasEnded(const fs::path& folder, const std::string& tag)
{
  const std::string name = folder.filename().string();
  const long pid = std::strtol(name.substr(name.rfind(tag) + tag.size()).c_str(), nullptr, 10);
  return pid <= 0 || (::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH);
}

constexpr const char* kPreviousTag = ".previous-";
constexpr const char* kPartialTag = ".partial-";
constexpr const char* kPartialMarker = ".tubularshape-partial-scene";

// A save interrupted between its two renames leaves the old scene as "<target>.previous-<pid>"
// and nothing at the target: put it back. Leftovers of finished or abandoned saves go.
void recoverInterruptedSave(const fs::path& target)
{
  std::error_code error;
  const std::vector<fs::path> previous = siblingsTagged(target, kPreviousTag);
  const bool targetExists = fs::exists(target, error);
  for (size_t k = 0; k < previous.size(); ++k)
  {
    if (!isSceneFolder(previous[k]) || !writerHasEnded(previous[k], kPreviousTag))
    {
      continue;
    }
    if (k == 0 && !targetExists)
    {
      fs::rename(previous[k], target, error);
    }
    else
    {
      fs::remove_all(previous[k], error);
    }
  }
  for (const fs::path& partial : siblingsTagged(target, kPartialTag))
  {
    // Ours: still marked as being written, or a whole scene that never reached its name.
    if ((fs::exists(partial / kPartialMarker, error) || isSceneFolder(partial)) &&
        writerHasEnded(partial, kPartialTag))
    {
      fs::remove_all(partial, error);
    }
  }
}

// A save may replace an empty folder or a scene folder; anything else is the user's.
void checkSaveTarget(const fs::path& target)
{
  std::error_code error;
  const fs::file_status status = fs::symlink_status(target, error);
  if (!fs::exists(status))
  {
    return;
  }
  if (!fs::is_directory(status))
  {
    throw InvalidInputError("it exists and is not a folder; choose another name");
  }
  if (fs::is_empty(target, error) || isSceneFolder(target))
  {
    return;
  }
  throw InvalidInputError("it exists and is not a scene folder (no " + std::string(kSceneFileName) +
                          " written by TubularShape in it), so it is left as it is; choose "
                          "another folder");
}

void writeSceneFile(vtkTubularScene* scene, const fs::path& staging)
{
  auto root = child("TubularScene");
  root->SetIntAttribute("version", kSceneFormatVersion);
  root->SetAttribute("application", "TubularShape");
  for (int i = 0; i < scene->GetNumberOfNodes(); ++i)
  {
    vtkTubularNode* node = scene->GetNthNode(i);
    auto element = child(node->GetNodeTagName());
    element->SetAttribute("id", node->GetID());
    element->SetAttribute("name", node->GetName());
    const std::string extension = storageExtension(node);
    if (!extension.empty())
    {
      const std::string file = std::string(node->GetID()) + extension;
      element->SetAttribute("file", file.c_str());
      writeNodeData(node, (staging / file).string());
      const std::string columns = columnTypesOf(node);
      if (!columns.empty())
      {
        element->SetAttribute("columnTypes", columns.c_str());
      }
    }
    for (const std::string& name : node->GetAttributeNames())
    {
      auto attribute = child("Attribute");
      attribute->SetAttribute("name", name.c_str());
      attribute->SetAttribute("value", node->GetAttribute(name.c_str()));
      element->AddNestedElement(attribute);
    }
    for (const std::string& role : node->GetNodeReferenceRoles())
    {
      auto reference = child("Reference");
      reference->SetAttribute("role", role.c_str());
      reference->SetAttribute("node", node->GetNodeReferenceID(role.c_str()));
      element->AddNestedElement(reference);
    }
    if (auto* parameters = vtkTubularParameterNode::SafeDownCast(node))
    {
      for (const std::string& name : parameters->GetParameterNames())
      {
        auto setting = child("Setting");
        setting->SetAttribute("name", name.c_str());
        setting->SetAttribute("value", parameters->GetParameter(name.c_str()));
        element->AddNestedElement(setting);
      }
    }
    root->AddNestedElement(element);
  }
  std::ofstream out(staging / kSceneFileName);
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  vtkIndent indent;
  vtkXMLUtilities::FlattenElement(root, out, &indent);
  out.flush();
  if (!out)
  {
    throw InvalidInputError(std::string("the scene file could not be written (") +
                            std::strerror(errno) + ")");
  }
}

} // namespace

void detail::setAfterFirstSceneRenameHook(std::function<void()> hook)
{
  afterFirstRenameHook() = std::move(hook);
}

void saveScene(vtkTubularScene* scene, const std::string& folder)
{
  if (folder.empty())
  {
    throw InvalidInputError("no scene folder given");
  }
  std::error_code error;
  const fs::path target = fs::absolute(folder, error).lexically_normal();
  const fs::path staging = target.string() + kPartialTag + std::to_string(::getpid());
  try
  {
    if (target.filename().empty())
    {
      throw InvalidInputError("not a folder name");
    }
    recoverInterruptedSave(target);
    checkSaveTarget(target);
    fs::remove_all(staging, error);
    fs::create_directories(staging);
    std::ofstream(staging / kPartialMarker) << "a scene being saved\n";
    writeSceneFile(scene, staging);
    fs::remove(staging / kPartialMarker);
    // Swap the new folder in; the old one goes only once the new one is in place. An
    // interruption between the renames is repaired by the next save or load.
    const fs::path previous = target.string() + kPreviousTag + std::to_string(::getpid());
    const bool existed = fs::exists(target);
    if (existed)
    {
      fs::rename(target, previous);
      if (afterFirstRenameHook())
      {
        afterFirstRenameHook()();
      }
    }
    try
    {
      fs::rename(staging, target);
    }
    catch (...)
    {
      if (existed)
      {
        fs::rename(previous, target);
      }
      throw;
    }
    fs::remove_all(previous, error);
  }
  catch (const InvalidInputError& problem)
  {
    fs::remove_all(staging, error);
    throw InvalidInputError("scene folder '" + folder + "': " + problem.what());
  }
  catch (const fs::filesystem_error& problem)
  {
    fs::remove_all(staging, error);
    throw InvalidInputError("scene folder '" + folder + "': " + problem.code().message());
  }
}

void loadScene(vtkTubularScene* scene, const std::string& folder)
{
  const std::string where = "scene folder '" + folder + "': ";
  if (folder.empty())
  {
    throw InvalidInputError("no scene folder given");
  }
  std::error_code error;
  const fs::path base = fs::absolute(folder, error).lexically_normal();
  if (error)
  {
    throw InvalidInputError(where + error.message());
  }
  recoverInterruptedSave(base);
  const fs::path sceneFile = base / kSceneFileName;
  if (!fs::is_regular_file(sceneFile, error))
  {
    throw InvalidInputError(
        where + (error ? error.message() : "no " + std::string(kSceneFileName) + " in it"));
  }
  const fs::path realBase = fs::canonical(base, error);
  std::string parseProblem;
  const vtkSmartPointer<vtkXMLDataElement> root = readXmlFile(sceneFile, &parseProblem);
  if (!root || std::string(root->GetName() ? root->GetName() : "") != "TubularScene")
  {
    throw InvalidInputError(where + kSceneFileName +
                            " is not a TubularShape scene file (or it is damaged)" +
                            (parseProblem.empty() ? "" : ": " + parseProblem));
  }
  int version = 0;
  if (!root->GetScalarAttribute("version", version) || version < 1)
  {
    throw InvalidInputError(where + "the scene file has no valid format version");
  }
  if (version > kSceneFormatVersion)
  {
    throw InvalidInputError(where + "saved by a newer TubularShape (scene format " +
                            std::to_string(version) + "); this build reads formats up to " +
                            std::to_string(kSceneFormatVersion));
  }
  std::vector<std::pair<std::string, vtkSmartPointer<vtkTubularNode>>> loaded;
  std::set<std::string> ids;
  for (int i = 0; i < root->GetNumberOfNestedElements(); ++i)
  {
    vtkXMLDataElement* element = root->GetNestedElement(i);
    const std::string tag = element->GetName();
    vtkSmartPointer<vtkTubularNode> node = createNodeForTag(tag);
    const char* id = element->GetAttribute("id");
    if (!node)
    {
      throw InvalidInputError(where + "unknown node type '" + tag + "'");
    }
    if (!id || !*id || !ids.insert(id).second)
    {
      throw InvalidInputError(where + "a " + tag + " node has a missing or repeated id");
    }
    node->SetName(element->GetAttribute("name") ? element->GetAttribute("name") : "");
    for (int k = 0; k < element->GetNumberOfNestedElements(); ++k)
    {
      vtkXMLDataElement* item = element->GetNestedElement(k);
      const std::string kind = item->GetName();
      const char* a = item->GetAttribute(kind == "Reference" ? "role" : "name");
      const char* b = item->GetAttribute(kind == "Reference" ? "node" : "value");
      if (!a || !b)
      {
        throw InvalidInputError(where + "node '" + id + "' has an incomplete " + kind + " entry");
      }
      if (kind == "Attribute")
      {
        node->SetAttribute(a, b);
      }
      else if (kind == "Reference")
      {
        node->SetNodeReferenceID(a, b);
      }
      else if (kind == "Setting" && vtkTubularParameterNode::SafeDownCast(node))
      {
        vtkTubularParameterNode::SafeDownCast(node)->SetParameter(a, b);
      }
    }
    if (const char* file = element->GetAttribute("file"))
    {
      if (!isSafeFileName(file))
      {
        throw InvalidInputError(where + "node '" + id + "' names the data file '" + file +
                                "', which is not inside the scene folder; refused");
      }
      const fs::path data = base / file;
      if (!fs::is_regular_file(data, error))
      {
        throw InvalidInputError(where + "the data file '" + std::string(file) + "' of node '" + id +
                                "' is missing");
      }
      // A link may point anywhere: the data must stay inside the folder.
      const fs::path realData = fs::canonical(data, error);
      if (error || realData.parent_path() != realBase)
      {
        throw InvalidInputError(where + "the data file '" + std::string(file) + "' of node '" + id +
                                "' is a link to a file outside the scene folder; refused");
      }
      const char* columns = element->GetAttribute("columnTypes");
      try
      {
        readNodeData(node, data.string(), columns ? columns : "");
      }
      catch (const Error& problem)
      {
        throw InvalidInputError(where + "node '" + id + "': " + problem.what());
      }
    }
    else if (!storageExtension(node).empty())
    {
      throw InvalidInputError(where + "node '" + std::string(id) + "' has no data file");
    }
    loaded.emplace_back(id, node);
  }
  for (const auto& [id, node] : loaded)
  {
    for (const std::string& role : node->GetNodeReferenceRoles())
    {
      const std::string target = node->GetNodeReferenceID(role.c_str());
      if (!ids.count(target))
      {
        throw InvalidInputError(where + "node '" + id + "' refers to a missing node '" + target +
                                "' (role " + role + ")");
      }
    }
  }
  scene->ReplaceNodes(loaded);
}

} // namespace tubular
