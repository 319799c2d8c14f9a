#include "vtkTubularLabelMapNode.h"

#include <vtkObjectFactory.h>

vtkStandardNewMacro(vtkTubularLabelMapNode);
