# The TubularSSM logics, a VTK module (wrapped for Python). vtkTubularSSMLogic and
# vtkTubularSSMAnalysisLogic are wrapped;
# the subject discovery, per-subject preparation and groupwise stage are plain C++ beside it.
vtk_module_add_module(TubularShape::TubularSSMLogic
  SOURCES vtkTubularSSMLogic.cxx vtkTubularSSMAnalysisLogic.cxx SSMSubjects.cxx SSMPreparation.cxx
    SSMModel.cxx SSMAnalysis.cxx SSMFit.cxx
  HEADERS vtkTubularSSMLogic.h vtkTubularSSMAnalysisLogic.h
  PRIVATE_HEADERS SSMSubjects.h SSMPreparation.h SSMModel.h SSMAnalysis.h SSMFit.h)
vtk_module_include(TubularShape::TubularSSMLogic PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
