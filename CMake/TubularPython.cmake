# The Python package `tubularshape`: VTK's wrapping of the scene classes and module logics, and
# the package's own Python files, in build/python/tubularshape (importable next to `vtk` from
# /usr/bin/python3 with PYTHONPATH=build/python).

set(TUBULAR_PYTHON_DIR ${CMAKE_BINARY_DIR}/python)
vtk_module_wrap_python(
  MODULES ${TUBULAR_VTK_MODULES}
  PYTHON_PACKAGE tubularshape
  MODULE_DESTINATION python
  BUILD_STATIC OFF
  INSTALL_HEADERS OFF
  TARGET TubularShape::Python)

file(GLOB TUBULAR_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/Python/tubularshape/*.py)
foreach(source ${TUBULAR_PYTHON_SOURCES})
  get_filename_component(name ${source} NAME)
  configure_file(${source} ${TUBULAR_PYTHON_DIR}/tubularshape/${name} COPYONLY)
endforeach()
