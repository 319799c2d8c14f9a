#pragma once

#include "Scene/vtkTubularNode.h"

#include <vtkSmartPointer.h>

class vtkPolyData;

/// A surface in RAS millimetres. Modifying the polydata (or replacing it) modifies the node.
class vtkTubularModelNode : public vtkTubularNode
{
public:
  static vtkTubularModelNode* New();
  vtkTypeMacro(vtkTubularModelNode, vtkTubularNode);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  const char* GetNodeTagName() override { return "Model"; }

  void SetAndObservePolyData(vtkPolyData* polyData);
  vtkPolyData* GetPolyData() const;

protected:
  vtkTubularModelNode();
  ~vtkTubularModelNode() override;

private:
  vtkSmartPointer<vtkPolyData> PolyData;
  unsigned long PolyDataObserver = 0;

  vtkTubularModelNode(const vtkTubularModelNode&) = delete;
  void operator=(const vtkTubularModelNode&) = delete;
};
