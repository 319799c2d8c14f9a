#include "Scene/vtkTubularNode.h"

#include "Scene/vtkTubularScene.h"

void vtkTubularNode::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "ID: " << this->ID << "\n" << indent << "Name: " << this->Name << "\n";
  for (const auto& [name, value] : this->Attributes.entries())
  {
    os << indent << "Attribute " << name << ": " << value << "\n";
  }
  for (const auto& [role, id] : this->References.entries())
  {
    os << indent << "Reference " << role << ": " << id << "\n";
  }
}

void vtkTubularNode::SetName(const char* name)
{
  const std::string value = name ? name : "";
  if (value != this->Name)
  {
    this->Name = value;
    this->Modified();
  }
}

void vtkTubularNode::SetAttribute(const char* name, const char* value)
{
  if (this->Attributes.set(name, value))
  {
    this->Modified();
  }
}

const char* vtkTubularNode::GetAttribute(const char* name) const
{
  return this->Attributes.get(name);
}

std::vector<std::string> vtkTubularNode::GetAttributeNames() const
{
  return this->Attributes.keys();
}

void vtkTubularNode::SetNodeReferenceID(const char* role, const char* id)
{
  if (this->References.set(role, id && *id ? id : nullptr))
  {
    this->Modified();
  }
}

const char* vtkTubularNode::GetNodeReferenceID(const char* role) const
{
  return this->References.get(role);
}

std::vector<std::string> vtkTubularNode::GetNodeReferenceRoles() const
{
  return this->References.keys();
}

vtkTubularNode* vtkTubularNode::GetNodeReference(const char* role) const
{
  const char* id = this->GetNodeReferenceID(role);
  return id && this->Scene ? this->Scene->GetNodeByID(id) : nullptr;
}

void vtkTubularNode::SetSceneAndID(vtkTubularScene* scene, const std::string& id)
{
  this->Scene = scene;
  this->ID = id;
}
