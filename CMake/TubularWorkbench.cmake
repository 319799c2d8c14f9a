# tubular_add_workbench_module(NAME <name> SOURCES <files...> LIBRARIES <targets...>)
# Builds a Workbench module (a Qt plugin, libqTubular<name>Module.so) into the loadable modules
# folder, where TubularWorkbench finds it at start.
set(TUBULAR_LOADABLE_MODULES_DIR ${CMAKE_BINARY_DIR}/lib/TubularShape/qt-loadable-modules)
function(tubular_add_workbench_module)
  cmake_parse_arguments(ARG "" "NAME" "SOURCES;LIBRARIES" ${ARGN})
  set(target qTubular${ARG_NAME}Module)
  add_library(${target} MODULE ${ARG_SOURCES})
  set_target_properties(${target} PROPERTIES AUTOMOC ON
    LIBRARY_OUTPUT_DIRECTORY ${TUBULAR_LOADABLE_MODULES_DIR})
  target_link_libraries(${target} PRIVATE TubularWorkbenchLib ${ARG_LIBRARIES})
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
  add_dependencies(TubularWorkbench ${target})
endfunction()
