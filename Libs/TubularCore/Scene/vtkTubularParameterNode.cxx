#include "Scene/vtkTubularParameterNode.h"

#include <vtkObjectFactory.h>

vtkStandardNewMacro(vtkTubularParameterNode);

void vtkTubularParameterNode::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  for (const auto& [name, value] : this->Parameters.entries())
  {
    os << indent << name << " = " << value << "\n";
  }
}

void vtkTubularParameterNode::SetParameter(const char* name, const char* value)
{
  if (this->Parameters.set(name, value))
  {
    this->Modified();
  }
}

const char* vtkTubularParameterNode::GetParameter(const char* name) const
{
  return this->Parameters.get(name);
}

std::vector<std::string> vtkTubularParameterNode::GetParameterNames() const
{
  return this->Parameters.keys();
}
