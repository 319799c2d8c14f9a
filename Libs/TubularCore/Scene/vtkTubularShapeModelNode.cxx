#include "vtkTubularShapeModelNode.h"

#include <vtkObjectFactory.h>

vtkStandardNewMacro(vtkTubularShapeModelNode);
