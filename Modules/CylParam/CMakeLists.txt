# CylParam: parameterize a tube onto a cylinder of optimal length.

# The logic (Logic/) is a VTK module built by the top level.

tubular_embed_cli_xml(${CMAKE_CURRENT_BINARY_DIR}/CylParamXml.h
  ${CMAKE_CURRENT_SOURCE_DIR}/CLI/CylParam.xml kCylParamXml)
add_library(CylParamCommand STATIC CLI/CylParamCommand.cxx)
target_include_directories(CylParamCommand PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/CLI
  PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(CylParamCommand PUBLIC CylParamLogic)

tubular_add_cli_module(NAME CylParam XML CLI/CylParam.xml
  SOURCES CLI/CylParam.cxx LIBRARIES CylParamCommand)

# The module's panel in the Workbench (a Qt plugin).
tubular_add_workbench_module(NAME CylParam SOURCES Widget/qTubularCylParamModule.cxx LIBRARIES CylParamLogic)

if(TUBULAR_BUILD_TESTING)
  add_subdirectory(Testing)
endif()
