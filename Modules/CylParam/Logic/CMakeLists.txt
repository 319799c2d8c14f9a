# The CylParam logic, a VTK module (wrapped for Python).
vtk_module_add_module(TubularShape::CylParamLogic
  SOURCES vtkCylParamLogic.cxx
  HEADERS vtkCylParamLogic.h)
