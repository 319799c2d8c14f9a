#include "vtkTubularPlateSetNode.h"

#include <vtkObjectFactory.h>

vtkStandardNewMacro(vtkTubularPlateSetNode);
