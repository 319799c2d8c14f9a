#include "Scene/vtkTubularMarkupsNode.h"

#include <vtkObjectFactory.h>

vtkStandardNewMacro(vtkTubularMarkupsNode);

void vtkTubularMarkupsNode::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "MarkupType: " << this->MarkupType << "\n";
  os << indent << "Control points: " << this->Points.size() << "\n";
}

void vtkTubularMarkupsNode::SetMarkupType(const char* type)
{
  const std::string value = type ? type : "Fiducial";
  if (value != this->MarkupType)
  {
    this->MarkupType = value;
    this->Modified();
  }
}

int vtkTubularMarkupsNode::AddControlPoint(double r, double a, double s, const char* label)
{
  const int index = static_cast<int>(this->Points.size());
  this->Points.push_back(
      {{r, a, s}, label ? label : std::string(this->GetName()) + "-" + std::to_string(index + 1),
       ""});
  this->Modified();
  return index;
}

void vtkTubularMarkupsNode::GetNthControlPointPosition(int n, double position[3]) const
{
  for (int k = 0; k < 3; ++k)
  {
    position[k] =
        n >= 0 && n < this->GetNumberOfControlPoints() ? this->Points[n].position[k] : 0.0;
  }
}

const char* vtkTubularMarkupsNode::GetNthControlPointLabel(int n) const
{
  return n >= 0 && n < this->GetNumberOfControlPoints() ? this->Points[n].label.c_str() : nullptr;
}

void vtkTubularMarkupsNode::SetNthControlPointLabel(int n, const char* label)
{
  if (n >= 0 && n < this->GetNumberOfControlPoints() && this->Points[n].label != (label ? label : ""))
  {
    this->Points[n].label = label ? label : "";
    this->Modified();
  }
}

const char* vtkTubularMarkupsNode::GetNthControlPointDescription(int n) const
{
  return n >= 0 && n < this->GetNumberOfControlPoints() ? this->Points[n].description.c_str()
                                                        : nullptr;
}

void vtkTubularMarkupsNode::SetNthControlPointDescription(int n, const char* description)
{
  const std::string text = description ? description : "";
  if (n >= 0 && n < this->GetNumberOfControlPoints() && this->Points[n].description != text)
  {
    this->Points[n].description = text;
    this->Modified();
  }
}

void vtkTubularMarkupsNode::RemoveNthControlPoint(int n)
{
  if (n >= 0 && n < this->GetNumberOfControlPoints())
  {
    this->Points.erase(this->Points.begin() + n);
    this->Modified();
  }
}

void vtkTubularMarkupsNode::RemoveAllControlPoints()
{
  if (!this->Points.empty())
  {
    this->Points.clear();
    this->Modified();
  }
}
