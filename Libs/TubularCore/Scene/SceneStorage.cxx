#include "Scene/SceneStorage.h"

#include "Core/Errors.h"
#include "IO/MarkupsIO.h"
#include "IO/MeshIO.h"
#include "IO/NrrdIO.h"
#include "IO/TableIO.h"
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
#include <vtkXMLUtilities.h>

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
  return text.size() >= suffix.size() && text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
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

void writeNodeData(vtkTubularNode* node, const std::string& path)
{
  if (auto* model = vtkTubularModelNode::SafeDownCast(node))
  {
    if (!model->GetPolyData())
    {
      throw InvalidInputError(std::string("model '") + node->GetName() + "' has no surface to save");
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
      markups->AddControlPoint(p[0], p[1], p[2], read->GetNthControlPointLabel(i));
    }
  }
  else if (auto* table = vtkTubularTableNode::SafeDownCast(node))
  {
    table->SetAndObserveTable(readCsv(path, columnTypes.empty() ? std::vector<std::string>() : split(columnTypes, ';')));
  }
}

void saveScene(vtkTubularScene* scene, const std::string& folder)
{
  if (folder.empty())
  {
    throw InvalidInputError("no scene folder given");
  }
  const fs::path target = fs::absolute(folder);
  const fs::path staging = target.string() + ".partial-" + std::to_string(::getpid());
  std::error_code ignored;
  fs::remove_all(staging, ignored);
  try
  {
    fs::create_directories(staging);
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
    {
      std::ofstream out(staging / kSceneFileName);
      out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
      vtkIndent indent;
      vtkXMLUtilities::FlattenElement(root, out, &indent);
      if (!out)
      {
        throw InvalidInputError("the scene file could not be written");
      }
    }
    // Swap the new folder in; the old one goes only once the new one is in place.
    const fs::path previous = target.string() + ".previous-" + std::to_string(::getpid());
    const bool existed = fs::exists(target);
    if (existed)
    {
      fs::rename(target, previous);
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
    fs::remove_all(previous, ignored);
  }
  catch (const InvalidInputError& error)
  {
    fs::remove_all(staging, ignored);
    throw InvalidInputError("scene folder '" + folder + "': " + error.what());
  }
  catch (const fs::filesystem_error& error)
  {
    fs::remove_all(staging, ignored);
    throw InvalidInputError("scene folder '" + folder + "': " + error.code().message());
  }
}

void loadScene(vtkTubularScene* scene, const std::string& folder)
{
  const std::string where = "scene folder '" + folder + "': ";
  const fs::path base = fs::path(folder);
  const fs::path sceneFile = base / kSceneFileName;
  if (!fs::is_regular_file(sceneFile))
  {
    throw InvalidInputError(where + "no " + kSceneFileName + " in it");
  }
  vtkSmartPointer<vtkXMLDataElement> root;
  root.TakeReference(vtkXMLUtilities::ReadElementFromFile(sceneFile.string().c_str()));
  if (!root || std::string(root->GetName() ? root->GetName() : "") != "TubularScene")
  {
    throw InvalidInputError(where + kSceneFileName + " is not a TubularShape scene file (or it is damaged)");
  }
  int version = 0;
  if (!root->GetScalarAttribute("version", version) || version < 1)
  {
    throw InvalidInputError(where + "the scene file has no valid format version");
  }
  if (version > kSceneFormatVersion)
  {
    throw InvalidInputError(where + "saved by a newer TubularShape (scene format " + std::to_string(version) +
                            "); this build reads formats up to " + std::to_string(kSceneFormatVersion));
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
      if (!fs::is_regular_file(data))
      {
        throw InvalidInputError(where + "the data file '" + std::string(file) + "' of node '" + id + "' is missing");
      }
      const char* columns = element->GetAttribute("columnTypes");
      readNodeData(node, data.string(), columns ? columns : "");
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
