#include "Scene/vtkTubularModelNode.h"

#include <vtkCallbackCommand.h>
#include <vtkCommand.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkPolyData.h>

vtkStandardNewMacro(vtkTubularModelNode);

vtkTubularModelNode::vtkTubularModelNode() = default;

vtkTubularModelNode::~vtkTubularModelNode()
{
  if (this->PolyData && this->PolyDataObserver)
  {
    this->PolyData->RemoveObserver(this->PolyDataObserver);
  }
}

void vtkTubularModelNode::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Points: " << (this->PolyData ? this->PolyData->GetNumberOfPoints() : 0) << "\n";
  os << indent << "Triangles: " << (this->PolyData ? this->PolyData->GetNumberOfPolys() : 0)
     << "\n";
}

void vtkTubularModelNode::SetAndObservePolyData(vtkPolyData* polyData)
{
  if (this->PolyData == polyData)
  {
    return;
  }
  if (this->PolyData && this->PolyDataObserver)
  {
    this->PolyData->RemoveObserver(this->PolyDataObserver);
    this->PolyDataObserver = 0;
  }
  this->PolyData = polyData;
  if (this->PolyData)
  {
    vtkNew<vtkCallbackCommand> forward;
    forward->SetClientData(this);
    forward->SetCallback([](vtkObject*, unsigned long, void* client, void*)
                         { static_cast<vtkTubularModelNode*>(client)->Modified(); });
    this->PolyDataObserver = this->PolyData->AddObserver(vtkCommand::ModifiedEvent, forward);
  }
  this->Modified();
}

vtkPolyData* vtkTubularModelNode::GetPolyData() const
{
  return this->PolyData;
}
