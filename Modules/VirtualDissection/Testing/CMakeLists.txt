tubular_add_gtest(NAME VirtualDissectionTests
  SOURCES VirtualDissectionTest.cpp
  LIBRARIES VirtualDissectionLogic VTK::IOImage)
target_compile_definitions(VirtualDissectionTests PRIVATE
  VIRTUALDISSECTION_EXECUTABLE="$<TARGET_FILE:VirtualDissection>")
add_dependencies(VirtualDissectionTests VirtualDissection)
