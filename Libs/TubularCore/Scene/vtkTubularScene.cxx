#include "Scene/vtkTubularScene.h"

#include "Core/Errors.h"
#include "IO/ImageIO.h"
#include "IO/MeshIO.h"
#include "Scene/SceneStorage.h"
#include "Scene/vtkTubularLabelMapNode.h"
#include "Scene/vtkTubularModelNode.h"

#include <vtkImageData.h>
#include <vtkMatrix4x4.h>
#include <vtkObjectFactory.h>
#include <vtkPolyData.h>

#include <algorithm>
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

bool vtkTubularScene::Save(const char* folder)
{
  this->ErrorMessage.clear();
  try
  {
    tubular::saveScene(this, folder ? folder : "");
    return true;
  }
  catch (const tubular::Error& error)
  {
    this->ErrorMessage = error.what();
    return false;
  }
  catch (const std::bad_alloc&)
  {
    this->ErrorMessage = "there is not enough memory";
    return false;
  }
  catch (const std::exception& error)
  {
    this->ErrorMessage = std::string("unexpected failure: ") + error.what();
    return false;
  }
}

bool vtkTubularScene::Load(const char* folder)
{
  this->ErrorMessage.clear();
  try
  {
    tubular::loadScene(this, folder ? folder : "");
    return true;
  }
  catch (const tubular::Error& error)
  {
    this->ErrorMessage = error.what();
    return false;
  }
  catch (const std::bad_alloc&)
  {
    this->ErrorMessage = "there is not enough memory";
    return false;
  }
  catch (const std::exception& error)
  {
    this->ErrorMessage = std::string("unexpected failure: ") + error.what();
    return false;
  }
}

namespace
{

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

vtkTubularModelNode* vtkTubularScene::AddModelFromFile(const char* path)
{
  this->ErrorMessage.clear();
  try
  {
    vtkNew<vtkTubularModelNode> node;
    node->SetAndObservePolyData(tubular::readSurface(path ? path : ""));
    node->SetName(fileNodeName(path).c_str());
    this->AddNode(node);
    return node;
  }
  catch (const tubular::Error& error)
  {
    this->ErrorMessage = error.what();
    return nullptr;
  }
  catch (const std::bad_alloc&)
  {
    this->ErrorMessage = std::string("'") + (path ? path : "") + "': there is not enough memory";
    return nullptr;
  }
  catch (const std::exception& error)
  {
    this->ErrorMessage =
        std::string("'") + (path ? path : "") + "': unexpected failure: " + error.what();
    return nullptr;
  }
}

vtkTubularVolumeNode* vtkTubularScene::AddVolumeFromFile(const char* path, bool labelMap)
{
  this->ErrorMessage.clear();
  try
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
    node->SetAndObserveImageData(tubular::readImage(path ? path : "", ijkToRas));
    node->SetIJKToRASMatrix(ijkToRas);
    node->SetName(fileNodeName(path).c_str());
    this->AddNode(node);
    return node;
  }
  catch (const tubular::Error& error)
  {
    this->ErrorMessage = error.what();
    return nullptr;
  }
  catch (const std::bad_alloc&)
  {
    this->ErrorMessage = std::string("'") + (path ? path : "") + "': there is not enough memory";
    return nullptr;
  }
  catch (const std::exception& error)
  {
    this->ErrorMessage =
        std::string("'") + (path ? path : "") + "': unexpected failure: " + error.what();
    return nullptr;
  }
}

bool vtkTubularScene::WriteNodeData(vtkTubularNode* node, const char* path)
{
  this->ErrorMessage.clear();
  try
  {
    if (!node || !path)
    {
      throw tubular::InvalidInputError("no node or no file name");
    }
    tubular::writeNodeData(node, path);
    return true;
  }
  catch (const tubular::Error& error)
  {
    this->ErrorMessage = error.what();
    return false;
  }
  catch (const std::bad_alloc&)
  {
    this->ErrorMessage = "there is not enough memory";
    return false;
  }
  catch (const std::exception& error)
  {
    this->ErrorMessage = std::string("unexpected failure: ") + error.what();
    return false;
  }
}
