#pragma once

#include "vtkTubularNode.h"

#include <vtkSmartPointer.h>

class vtkImageData;
class vtkMatrix4x4;

/// An image: vtkImageData with its voxel grid (origin 0, spacing 1) and, separately, the
/// IJK-to-RAS matrix that places it in the scene, as Slicer's volume nodes. Saved as NRRD.
class vtkTubularVolumeNode : public vtkTubularNode
{
public:
  static vtkTubularVolumeNode* New();
  vtkTypeMacro(vtkTubularVolumeNode, vtkTubularNode);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  const char* GetNodeTagName() override { return "Volume"; }

  void SetAndObserveImageData(vtkImageData* image);
  vtkImageData* GetImageData() const;

  /// Copies `matrix` (IJK to RAS, millimetres).
  void SetIJKToRASMatrix(vtkMatrix4x4* matrix);
  /// Copies the IJK-to-RAS matrix into `matrix`.
  void GetIJKToRASMatrix(vtkMatrix4x4* matrix) const;

protected:
  vtkTubularVolumeNode();
  ~vtkTubularVolumeNode() override;

private:
  vtkSmartPointer<vtkImageData> ImageData;
  vtkSmartPointer<vtkMatrix4x4> IJKToRAS;
  unsigned long ImageObserver = 0;

  vtkTubularVolumeNode(const vtkTubularVolumeNode&) = delete;
  void operator=(const vtkTubularVolumeNode&) = delete;
};
