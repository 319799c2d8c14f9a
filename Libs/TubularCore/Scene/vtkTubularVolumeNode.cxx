#include "vtkTubularVolumeNode.h"

#include <vtkCallbackCommand.h>
#include <vtkCommand.h>
#include <vtkImageData.h>
#include <vtkMatrix4x4.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>

vtkStandardNewMacro(vtkTubularVolumeNode);

vtkTubularVolumeNode::vtkTubularVolumeNode() : IJKToRAS(vtkSmartPointer<vtkMatrix4x4>::New()) {}

vtkTubularVolumeNode::~vtkTubularVolumeNode()
{
  if (this->ImageData && this->ImageObserver)
  {
    this->ImageData->RemoveObserver(this->ImageObserver);
  }
}

void vtkTubularVolumeNode::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  if (this->ImageData)
  {
    int dims[3];
    this->ImageData->GetDimensions(dims);
    os << indent << "Dimensions: " << dims[0] << " x " << dims[1] << " x " << dims[2] << "\n";
  }
}

void vtkTubularVolumeNode::SetAndObserveImageData(vtkImageData* image)
{
  if (this->ImageData == image)
  {
    return;
  }
  if (this->ImageData && this->ImageObserver)
  {
    this->ImageData->RemoveObserver(this->ImageObserver);
    this->ImageObserver = 0;
  }
  this->ImageData = image;
  if (image)
  {
    vtkNew<vtkCallbackCommand> forward;
    forward->SetClientData(this);
    forward->SetCallback([](vtkObject*, unsigned long, void* client, void*)
                         { static_cast<vtkTubularVolumeNode*>(client)->Modified(); });
    this->ImageObserver = image->AddObserver(vtkCommand::ModifiedEvent, forward);
  }
  this->Modified();
}

vtkImageData* vtkTubularVolumeNode::GetImageData() const
{
  return this->ImageData;
}

void vtkTubularVolumeNode::SetIJKToRASMatrix(vtkMatrix4x4* matrix)
{
  if (matrix)
  {
    this->IJKToRAS->DeepCopy(matrix);
    this->Modified();
  }
}

void vtkTubularVolumeNode::GetIJKToRASMatrix(vtkMatrix4x4* matrix) const
{
  if (matrix)
  {
    matrix->DeepCopy(this->IJKToRAS);
  }
}
