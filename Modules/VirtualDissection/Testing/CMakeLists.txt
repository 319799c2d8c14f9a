tubular_add_gtest(NAME VirtualDissectionTests
  SOURCES VirtualDissectionTest.cpp PolypCandidatesTest.cpp ColonRegistrationLogicTest.cpp
  LIBRARIES VirtualDissectionLogic VTK::IOImage)
target_compile_definitions(VirtualDissectionTests PRIVATE
  VIRTUALDISSECTION_EXECUTABLE="$<TARGET_FILE:VirtualDissection>"
  POLYPCANDIDATES_EXECUTABLE="$<TARGET_FILE:PolypCandidates>"
  COLONREGISTRATION_EXECUTABLE="$<TARGET_FILE:ColonRegistration>")
add_dependencies(VirtualDissectionTests VirtualDissection PolypCandidates ColonRegistration)
