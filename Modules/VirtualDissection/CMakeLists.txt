# VirtualDissection: unfold, shade and navigate the colon.

# The logic (Logic/) is a VTK module built by the top level.

tubular_embed_cli_xml(${CMAKE_CURRENT_BINARY_DIR}/VirtualDissectionXml.h
  ${CMAKE_CURRENT_SOURCE_DIR}/CLI/VirtualDissection.xml kVirtualDissectionXml)
add_library(VirtualDissectionCommand STATIC CLI/VirtualDissectionCommand.cxx)
target_include_directories(VirtualDissectionCommand PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/CLI
  PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(VirtualDissectionCommand PUBLIC VirtualDissectionLogic)

tubular_add_cli_module(NAME VirtualDissection XML CLI/VirtualDissection.xml
  SOURCES CLI/VirtualDissection.cxx LIBRARIES VirtualDissectionCommand)

# The module's panel in the Workbench (a Qt plugin).
tubular_add_workbench_module(NAME VirtualDissection SOURCES Widget/qTubularVirtualDissectionModule.cxx LIBRARIES VirtualDissectionLogic)

if(TUBULAR_BUILD_TESTING)
  add_subdirectory(Testing)
endif()
