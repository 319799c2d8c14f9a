# TubularSegment: from a CT volume or a label map to a clean surface. The logic lives in
# TubularCore (Segmentation/) so that every module can segment; this is its command and its
# Slicer CLI module.
tubular_embed_cli_xml(${CMAKE_CURRENT_BINARY_DIR}/TubularSegmentXml.h
  ${CMAKE_CURRENT_SOURCE_DIR}/TubularSegment.xml kTubularSegmentXml)
add_library(SegmentCommand STATIC SegmentCommand.cxx)
target_include_directories(SegmentCommand PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
  PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(SegmentCommand PUBLIC TubularCore)

tubular_add_cli_module(NAME TubularSegment XML TubularSegment.xml
  SOURCES TubularSegment.cxx LIBRARIES SegmentCommand)
