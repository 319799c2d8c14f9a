#include "Scene/vtkTubularScene.h"

#include <vtkObjectFactory.h>

#include <algorithm>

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
