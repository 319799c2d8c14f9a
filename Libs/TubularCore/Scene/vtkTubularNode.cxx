#include "Scene/vtkTubularNode.h"

#include "Scene/vtkTubularScene.h"

void vtkTubularNode::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "ID: " << this->ID << "\n" << indent << "Name: " << this->Name << "\n";
  for (const auto& [name, value] : this->Attributes)
  {
    os << indent << "Attribute " << name << ": " << value << "\n";
  }
  for (const auto& [role, id] : this->References)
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
  if (!name)
  {
    return;
  }
  if (!value)
  {
    if (this->Attributes.erase(name))
    {
      this->Modified();
    }
    return;
  }
  auto found = this->Attributes.find(name);
  if (found == this->Attributes.end() || found->second != value)
  {
    this->Attributes[name] = value;
    this->Modified();
  }
}

const char* vtkTubularNode::GetAttribute(const char* name) const
{
  const auto found = name ? this->Attributes.find(name) : this->Attributes.end();
  return found == this->Attributes.end() ? nullptr : found->second.c_str();
}

std::vector<std::string> vtkTubularNode::GetAttributeNames() const
{
  std::vector<std::string> names;
  for (const auto& entry : this->Attributes)
  {
    names.push_back(entry.first);
  }
  return names;
}

void vtkTubularNode::SetNodeReferenceID(const char* role, const char* id)
{
  if (!role)
  {
    return;
  }
  if (!id || !*id)
  {
    if (this->References.erase(role))
    {
      this->Modified();
    }
    return;
  }
  auto found = this->References.find(role);
  if (found == this->References.end() || found->second != id)
  {
    this->References[role] = id;
    this->Modified();
  }
}

const char* vtkTubularNode::GetNodeReferenceID(const char* role) const
{
  const auto found = role ? this->References.find(role) : this->References.end();
  return found == this->References.end() ? nullptr : found->second.c_str();
}

std::vector<std::string> vtkTubularNode::GetNodeReferenceRoles() const
{
  std::vector<std::string> roles;
  for (const auto& entry : this->References)
  {
    roles.push_back(entry.first);
  }
  return roles;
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
