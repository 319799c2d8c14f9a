# The PlateDesign logic, a VTK module (wrapped for Python). Only vtkPlateDesignLogic is wrapped;
# the run itself is plain C++ beside it.
vtk_module_add_module(TubularShape::PlateDesignLogic
  SOURCES vtkPlateDesignLogic.cxx PlateDesignRun.cxx
  HEADERS vtkPlateDesignLogic.h
  PRIVATE_HEADERS PlateDesignRun.h)
vtk_module_include(TubularShape::PlateDesignLogic PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
