#pragma once

#include "vtkTubularModelNode.h"

/// A set of fixation-plate shapes, all in one surface whose cell array PlateId tells the plates
/// apart (filled by PlateDesign). Saved as VTP.
class vtkTubularPlateSetNode : public vtkTubularModelNode
{
public:
  static vtkTubularPlateSetNode* New();
  vtkTypeMacro(vtkTubularPlateSetNode, vtkTubularModelNode);

  const char* GetNodeTagName() override { return "PlateSet"; }

protected:
  vtkTubularPlateSetNode() = default;
  ~vtkTubularPlateSetNode() override = default;

private:
  vtkTubularPlateSetNode(const vtkTubularPlateSetNode&) = delete;
  void operator=(const vtkTubularPlateSetNode&) = delete;
};
