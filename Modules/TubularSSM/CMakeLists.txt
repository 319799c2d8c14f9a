# TubularSSM: a statistical shape model with optimized correspondence from a folder of
# segmentations.

# The logic (Logic/) is a VTK module built by the top level.

tubular_embed_cli_xml(${CMAKE_CURRENT_BINARY_DIR}/TubularSSMXml.h
  ${CMAKE_CURRENT_SOURCE_DIR}/CLI/TubularSSM.xml kTubularSSMXml)
add_library(TubularSSMCommand STATIC CLI/TubularSSMCommand.cxx)
target_include_directories(TubularSSMCommand PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/CLI
  PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(TubularSSMCommand PUBLIC TubularSSMLogic)

tubular_add_cli_module(NAME TubularSSM XML CLI/TubularSSM.xml
  SOURCES CLI/TubularSSM.cxx LIBRARIES TubularSSMCommand)

tubular_embed_cli_xml(${CMAKE_CURRENT_BINARY_DIR}/TubularSSMAnalysisXml.h
  ${CMAKE_CURRENT_SOURCE_DIR}/CLI/TubularSSMAnalysis.xml kTubularSSMAnalysisXml)
add_library(TubularSSMAnalysisCommand STATIC CLI/TubularSSMAnalysisCommand.cxx)
target_include_directories(TubularSSMAnalysisCommand PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/CLI
  PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(TubularSSMAnalysisCommand PUBLIC TubularSSMLogic)
tubular_add_cli_module(NAME TubularSSMAnalysis XML CLI/TubularSSMAnalysis.xml
  SOURCES CLI/TubularSSMAnalysis.cxx LIBRARIES TubularSSMAnalysisCommand)

# The module's panel in the Workbench (a Qt plugin).
tubular_add_workbench_module(NAME SSM SOURCES Widget/qTubularSSMModule.cxx LIBRARIES TubularSSMLogic)

if(TUBULAR_BUILD_TESTING)
  add_subdirectory(Testing)
endif()
