#pragma once

#include "vtkTubularModelNode.h"

/// A statistical shape model: the mean surface with one point array per mode of variation,
/// the variances and the subjects' coefficients in field data (filled by TubularSSM). Saved as
/// VTP, readable by any VTK tool.
class vtkTubularShapeModelNode : public vtkTubularModelNode
{
public:
  static vtkTubularShapeModelNode* New();
  vtkTypeMacro(vtkTubularShapeModelNode, vtkTubularModelNode);

  const char* GetNodeTagName() override { return "ShapeModel"; }

protected:
  vtkTubularShapeModelNode() = default;
  ~vtkTubularShapeModelNode() override = default;

private:
  vtkTubularShapeModelNode(const vtkTubularShapeModelNode&) = delete;
  void operator=(const vtkTubularShapeModelNode&) = delete;
};
