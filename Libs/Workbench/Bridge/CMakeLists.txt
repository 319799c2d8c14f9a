# The Workbench's scripting surface as a VTK class (no Qt), wrapped for Python so that the
# console and --python-script reach the running application (tubularshape.workbench).
vtk_module_add_module(TubularShape::WorkbenchBridge
  SOURCES vtkTubularWorkbenchBridge.cxx
  HEADERS vtkTubularWorkbenchBridge.h
  PRIVATE_HEADERS WorkbenchHost.h)
