#pragma once

#include "vtkTubularNode.h"

#include <vtkSmartPointer.h>

class vtkTable;

/// A table of results (vtkTable). Saved as CSV.
class vtkTubularTableNode : public vtkTubularNode
{
public:
  static vtkTubularTableNode* New();
  vtkTypeMacro(vtkTubularTableNode, vtkTubularNode);

  const char* GetNodeTagName() override { return "Table"; }

  void SetAndObserveTable(vtkTable* table);
  vtkTable* GetTable() const;

protected:
  vtkTubularTableNode();
  ~vtkTubularTableNode() override = default;

private:
  vtkSmartPointer<vtkTable> Table;

  vtkTubularTableNode(const vtkTubularTableNode&) = delete;
  void operator=(const vtkTubularTableNode&) = delete;
};
