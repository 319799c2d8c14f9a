# The Workbench: the host viewer (Qt 5 Widgets + VTK views + an embedded Python console).
# Bridge/ (the scripting surface, no Qt) is a VTK module built and wrapped at the top level.

set(CMAKE_AUTOMOC ON)

add_library(TubularWorkbenchLib SHARED
  CliModules.cxx
  MainWindow.cxx
  Panels.cxx
  PythonConsole.cxx
  Views.cxx
  ViewLayout.cxx)
target_include_directories(TubularWorkbenchLib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
  ${CMAKE_CURRENT_SOURCE_DIR}/Bridge)
target_link_libraries(TubularWorkbenchLib
  PUBLIC Qt5::Widgets TubularShape::TubularCore TubularShape::WorkbenchBridge
    VTK::GUISupportQt VTK::RenderingCore VTK::RenderingOpenGL2 VTK::InteractionStyle
  PRIVATE Qt5::OpenGL Qt5::Test VTK::RenderingImage VTK::RenderingAnnotation VTK::FiltersCore
    VTK::FiltersSources VTK::PythonInterpreter VTK::WrappingPythonCore VTK::Python
    VTK::RenderingFreeType Python3::Python)
set_target_properties(TubularWorkbenchLib PROPERTIES OUTPUT_NAME TubularWorkbench)
target_compile_options(TubularWorkbenchLib PRIVATE -Wall)
vtk_module_autoinit(TARGETS TubularWorkbenchLib MODULES
  VTK::RenderingCore VTK::RenderingOpenGL2 VTK::RenderingFreeType VTK::InteractionStyle
  VTK::RenderingImage)

add_executable(TubularWorkbench main.cxx)
target_link_libraries(TubularWorkbench PRIVATE TubularWorkbenchLib)
# The Python package the console imports lives in the build's python/ folder.
add_dependencies(TubularWorkbench TubularShape::Python)

# The panel of the shared Segmentation logic (it has no module folder of its own).
tubular_add_workbench_module(NAME Segmentation SOURCES Segmentation/qTubularSegmentationModule.cxx)
