#include "vtkTubularTableNode.h"

#include <vtkObjectFactory.h>
#include <vtkTable.h>

vtkStandardNewMacro(vtkTubularTableNode);

vtkTubularTableNode::vtkTubularTableNode() : Table(vtkSmartPointer<vtkTable>::New()) {}

void vtkTubularTableNode::SetAndObserveTable(vtkTable* table)
{
  this->Table = table;
  this->Modified();
}

vtkTable* vtkTubularTableNode::GetTable() const
{
  return this->Table;
}
