#include "Scene/vtkTubularParameterNode.h"

#include <vtkObjectFactory.h>

vtkStandardNewMacro(vtkTubularParameterNode);

void vtkTubularParameterNode::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  for (const auto& [name, value] : this->Parameters)
  {
    os << indent << name << " = " << value << "\n";
  }
}

void vtkTubularParameterNode::SetParameter(const char* name, const char* value)
{
  if (!name)
  {
    return;
  }
  if (!value)
  {
    if (this->Parameters.erase(name))
    {
      this->Modified();
    }
    return;
  }
  auto found = this->Parameters.find(name);
  if (found == this->Parameters.end() || found->second != value)
  {
    this->Parameters[name] = value;
    this->Modified();
  }
}

const char* vtkTubularParameterNode::GetParameter(const char* name) const
{
  const auto found = name ? this->Parameters.find(name) : this->Parameters.end();
  return found == this->Parameters.end() ? nullptr : found->second.c_str();
}

std::vector<std::string> vtkTubularParameterNode::GetParameterNames() const
{
  std::vector<std::string> names;
  for (const auto& entry : this->Parameters)
  {
    names.push_back(entry.first);
  }
  return names;
}
