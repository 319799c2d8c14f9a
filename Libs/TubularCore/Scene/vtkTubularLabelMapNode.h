#pragma once

#include "vtkTubularVolumeNode.h"

/// A label map: an integer image whose values name structures (0 = background).
class vtkTubularLabelMapNode : public vtkTubularVolumeNode
{
public:
  static vtkTubularLabelMapNode* New();
  vtkTypeMacro(vtkTubularLabelMapNode, vtkTubularVolumeNode);

  const char* GetNodeTagName() override { return "LabelMap"; }

protected:
  vtkTubularLabelMapNode() = default;
  ~vtkTubularLabelMapNode() override = default;

private:
  vtkTubularLabelMapNode(const vtkTubularLabelMapNode&) = delete;
  void operator=(const vtkTubularLabelMapNode&) = delete;
};
