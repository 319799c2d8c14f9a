#include "Scene/vtkTubularScene.h"

#include "Core/Errors.h"
#include "IO/ImageIO.h"
#include "IO/MarkupsIO.h"
#include "IO/MeshIO.h"
#include "Scene/SceneStorage.h"
#include "Scene/vtkTubularLabelMapNode.h"
#include "Scene/vtkTubularMarkupsNode.h"
#include "Scene/vtkTubularModelNode.h"

#include <vtkImageData.h>
#include <vtkMatrix4x4.h>
#include <vtkObjectFactory.h>
#include <vtkPolyData.h>

#include <algorithm>
#include <functional>
#include <string>

vtkStandardNewMacro(vtkTubularScene);

vtkTubularScene::~vtkTubularScene()
{
  for (auto& node : this->Nodes)
  {
    node->SetSceneAndID(nullptr, node->GetID());
  }
}

void vtkTubularScene::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  for (const auto& node : this->Nodes)
  {
    os << indent << node->GetID() << " (" << node->GetNodeTagName() << ") " << node->GetName()
       << "\n";
  }
}

vtkTubularNode* vtkTubularScene::AddNode(vtkTubularNode* node)
{
  if (!node || node->GetScene())
  {
    return node;
  }
  const std::string className = node->GetClassName();
  std::string id;
  do
  {
    id = className + std::to_string(++this->NextIndex[className]);
  } while (this->GetNodeByID(id.c_str()));
  node->SetSceneAndID(this, id);
  if (!*node->GetName())
  {
    node->SetName(id.c_str());
  }
  this->Nodes.emplace_back(node);
  this->InvokeEvent(NodeAddedEvent, node);
  this->Modified();
  return node;
}

void vtkTubularScene::RemoveNode(vtkTubularNode* node)
{
  const auto found = std::find(this->Nodes.begin(), this->Nodes.end(), node);
  if (found == this->Nodes.end())
  {
    return;
  }
  vtkSmartPointer<vtkTubularNode> keep = node;
  this->Nodes.erase(found);
  for (auto& other : this->Nodes)
  {
    for (const std::string& role : other->GetNodeReferenceRoles())
    {
      const char* id = other->GetNodeReferenceID(role.c_str());
      if (id && std::string(id) == node->GetID())
      {
        other->SetNodeReferenceID(role.c_str(), nullptr);
      }
    }
  }
  node->SetSceneAndID(nullptr, node->GetID());
  this->InvokeEvent(NodeRemovedEvent, node);
  this->Modified();
}

vtkTubularNode* vtkTubularScene::GetNthNode(int n) const
{
  return n >= 0 && n < this->GetNumberOfNodes() ? this->Nodes[n].Get() : nullptr;
}

vtkTubularNode* vtkTubularScene::GetNodeByID(const char* id) const
{
  return id ? this->FindNode([id](vtkTubularNode* node)
                             { return std::string(node->GetID()) == id; })
            : nullptr;
}

vtkTubularNode* vtkTubularScene::GetFirstNodeByName(const char* name) const
{
  return name ? this->FindNode([name](vtkTubularNode* node)
                               { return std::string(node->GetName()) == name; })
              : nullptr;
}

vtkTubularNode* vtkTubularScene::FindNode(const std::function<bool(vtkTubularNode*)>& matches) const
{
  for (const auto& node : this->Nodes)
  {
    if (matches(node))
    {
      return node;
    }
  }
  return nullptr;
}

void vtkTubularScene::Clear()
{
  while (!this->Nodes.empty())
  {
    this->RemoveNode(this->Nodes.back());
  }
}

void vtkTubularScene::ReplaceNodes(
    const std::vector<std::pair<std::string, vtkSmartPointer<vtkTubularNode>>>& nodes)
{
  this->Clear();
  this->NextIndex.clear();
  for (const auto& [id, node] : nodes)
  {
    node->SetSceneAndID(this, id);
    this->Nodes.push_back(node);
    // Keep new IDs clear of loaded ones: "<Class><n>" advances the class's counter.
    const std::string className = node->GetClassName();
    if (id.rfind(className, 0) == 0)
    {
      const std::string suffix = id.substr(className.size());
      if (!suffix.empty() && suffix.size() < 10 &&
          suffix.find_first_not_of("0123456789") == std::string::npos)
      {
        this->NextIndex[className] = std::max(this->NextIndex[className], std::stoi(suffix));
      }
    }
  }
  for (const auto& entry : nodes)
  {
    this->InvokeEvent(NodeAddedEvent, entry.second.Get());
  }
  this->Modified();
}

namespace
{

// Runs `work`, turning every exception into a message that starts with `subject` (the file or
// folder concerned): what the Python wrapping and the CLIs report instead of aborting.
bool guarded(std::string& message, const std::string& subject, const std::function<void()>& work)
{
  message.clear();
  const std::string prefix = subject.empty() ? "" : "'" + subject + "': ";
  try
  {
    work();
    return true;
  }
  catch (const tubular::Error& error)
  {
    message = error.what();
  }
  catch (const std::bad_alloc&)
  {
    message = prefix + "there is not enough memory";
  }
  catch (const std::exception& error)
  {
    message = prefix + "unexpected failure: " + error.what();
  }
  return false;
}

// The name a node read from `path` gets: the file's (or folder's) own name.
std::string fileNodeName(const char* path)
{
  std::string name = path ? path : "";
  while (name.size() > 1 && name.back() == '/')
  {
    name.pop_back();
  }
  return name.substr(name.find_last_of('/') + 1);
}

} // namespace

bool vtkTubularScene::Save(const char* folder)
{
  return guarded(this->ErrorMessage, folder ? folder : "",
                 [&] { tubular::saveScene(this, folder ? folder : ""); });
}

bool vtkTubularScene::Load(const char* folder)
{
  return guarded(this->ErrorMessage, folder ? folder : "",
                 [&] { tubular::loadScene(this, folder ? folder : ""); });
}

vtkTubularModelNode* vtkTubularScene::AddModelFromFile(const char* path)
{
  vtkNew<vtkTubularModelNode> node;
  const bool read =
      guarded(this->ErrorMessage, path ? path : "",
              [&] { node->SetAndObservePolyData(tubular::readSurface(path ? path : "")); });
  if (!read)
  {
    return nullptr;
  }
  node->SetName(fileNodeName(path).c_str());
  this->AddNode(node);
  return node;
}

vtkTubularMarkupsNode* vtkTubularScene::AddMarkupsFromFile(const char* path)
{
  vtkSmartPointer<vtkTubularMarkupsNode> node;
  const bool read = guarded(this->ErrorMessage, path ? path : "",
                            [&] { node = tubular::readMarkups(path ? path : ""); });
  if (!read || !node)
  {
    return nullptr;
  }
  node->SetName(fileNodeName(path).c_str());
  this->AddNode(node);
  return node;
}

vtkTubularVolumeNode* vtkTubularScene::AddVolumeFromFile(const char* path, bool labelMap,
                                                         const char* seriesUid)
{
  vtkSmartPointer<vtkTubularVolumeNode> node;
  if (labelMap)
  {
    node = vtkSmartPointer<vtkTubularLabelMapNode>::New();
  }
  else
  {
    node = vtkSmartPointer<vtkTubularVolumeNode>::New();
  }
  vtkNew<vtkMatrix4x4> ijkToRas;
  const bool read = guarded(
      this->ErrorMessage, path ? path : "",
      [&]
      {
        node->SetAndObserveImageData(tubular::readImage(path ? path : "", ijkToRas, nullptr,
                                                        seriesUid ? seriesUid : ""));
      });
  if (!read)
  {
    return nullptr;
  }
  node->SetIJKToRASMatrix(ijkToRas);
  node->SetName(fileNodeName(path).c_str());
  this->AddNode(node);
  return node;
}

bool vtkTubularScene::WriteNodeData(vtkTubularNode* node, const char* path)
{
  return guarded(this->ErrorMessage, path ? path : "",
                 [&]
                 {
                   if (!node || !path)
                   {
                     throw tubular::InvalidInputError("no node or no file name");
                   }
                   tubular::writeNodeData(node, path);
                 });
}
