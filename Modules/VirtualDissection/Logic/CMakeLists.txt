# The VirtualDissection logic, a VTK module (wrapped for Python).
vtk_module_add_module(TubularShape::VirtualDissectionLogic
  SOURCES vtkVirtualDissectionLogic.cxx vtkPolypCandidatesLogic.cxx vtkColonRegistrationLogic.cxx
  HEADERS vtkVirtualDissectionLogic.h vtkPolypCandidatesLogic.h vtkColonRegistrationLogic.h)
