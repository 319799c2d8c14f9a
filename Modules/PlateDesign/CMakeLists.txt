# PlateDesign: fixation-plate shapes that fit a population, from a TubularSSM model and a region
# of contact on its mean.

# The logic (Logic/) is a VTK module built by the top level.

tubular_embed_cli_xml(${CMAKE_CURRENT_BINARY_DIR}/PlateDesignXml.h
  ${CMAKE_CURRENT_SOURCE_DIR}/CLI/PlateDesign.xml kPlateDesignXml)
add_library(PlateDesignCommand STATIC CLI/PlateDesignCommand.cxx)
target_include_directories(PlateDesignCommand PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/CLI
  PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(PlateDesignCommand PUBLIC PlateDesignLogic)

tubular_add_cli_module(NAME PlateDesign XML CLI/PlateDesign.xml
  SOURCES CLI/PlateDesign.cxx LIBRARIES PlateDesignCommand)

if(TUBULAR_BUILD_TESTING)
  add_subdirectory(Testing)
endif()
