tubular_add_gtest(NAME VirtualDissectionTests
  SOURCES VirtualDissectionTest.cpp
  LIBRARIES VirtualDissectionLogic VTK::IOImage)
target_include_directories(VirtualDissectionTests PRIVATE ${PROJECT_SOURCE_DIR}/Testing/Support)
target_compile_definitions(VirtualDissectionTests PRIVATE
  VIRTUALDISSECTION_EXECUTABLE="$<TARGET_FILE:VirtualDissection>")
add_dependencies(VirtualDissectionTests VirtualDissection)
