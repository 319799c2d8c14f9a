# The TubularSSM logic, a VTK module (wrapped for Python). Only vtkTubularSSMLogic is wrapped;
# the subject discovery, per-subject preparation and groupwise stage are plain C++ beside it.
vtk_module_add_module(TubularShape::TubularSSMLogic
  SOURCES vtkTubularSSMLogic.cxx SSMSubjects.cxx SSMPreparation.cxx SSMModel.cxx
  HEADERS vtkTubularSSMLogic.h
  PRIVATE_HEADERS SSMSubjects.h SSMPreparation.h SSMModel.h)
vtk_module_include(TubularShape::TubularSSMLogic PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
