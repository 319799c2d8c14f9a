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

# PolypCandidates: computer-aided detection of polyps on the colon surface, a CLI of its own.
tubular_embed_cli_xml(${CMAKE_CURRENT_BINARY_DIR}/PolypCandidatesXml.h
  ${CMAKE_CURRENT_SOURCE_DIR}/CLI/PolypCandidates.xml kPolypCandidatesXml)
add_library(PolypCandidatesCommand STATIC CLI/PolypCandidatesCommand.cxx)
target_include_directories(PolypCandidatesCommand PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/CLI
  PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(PolypCandidatesCommand PUBLIC VirtualDissectionLogic)

tubular_add_cli_module(NAME PolypCandidates XML CLI/PolypCandidates.xml
  SOURCES CLI/PolypCandidates.cxx LIBRARIES PolypCandidatesCommand)

# ColonRegistration: prone-supine registration of two scans of one colon, a CLI of its own.
tubular_embed_cli_xml(${CMAKE_CURRENT_BINARY_DIR}/ColonRegistrationXml.h
  ${CMAKE_CURRENT_SOURCE_DIR}/CLI/ColonRegistration.xml kColonRegistrationXml)
add_library(ColonRegistrationCommand STATIC CLI/ColonRegistrationCommand.cxx)
target_include_directories(ColonRegistrationCommand PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/CLI
  PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(ColonRegistrationCommand PUBLIC VirtualDissectionLogic)

tubular_add_cli_module(NAME ColonRegistration XML CLI/ColonRegistration.xml
  SOURCES CLI/ColonRegistration.cxx LIBRARIES ColonRegistrationCommand)

# The module's panel in the Workbench (a Qt plugin).
tubular_add_workbench_module(NAME VirtualDissection SOURCES Widget/qTubularVirtualDissectionModule.cxx LIBRARIES VirtualDissectionLogic)
tubular_add_workbench_module(NAME PolypCandidates SOURCES Widget/qTubularPolypCandidatesModule.cxx LIBRARIES VirtualDissectionLogic)
tubular_add_workbench_module(NAME ColonRegistration SOURCES Widget/qTubularColonRegistrationModule.cxx LIBRARIES VirtualDissectionLogic)

if(TUBULAR_BUILD_TESTING)
  add_subdirectory(Testing)
endif()
