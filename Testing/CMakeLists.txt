# Cross-module tests, real-data tests, Python tests and benchmarks.

tubular_add_gtest(NAME RealDataTests SOURCES RealData/RealDataTest.cpp
  LIBRARIES TubularCore LABELS realdata)

tubular_add_gtest(NAME CommandSafetyTests
  SOURCES Commands/CommandSafetyTest.cpp Commands/CommandOptionsTest.cpp
  LIBRARIES TubularCore)
target_compile_definitions(CommandSafetyTests PRIVATE
  TUBULAR_COMMAND="$<TARGET_FILE:tubular>" CYLPARAM_EXECUTABLE="$<TARGET_FILE:CylParam>"
  VIRTUALDISSECTION_EXECUTABLE="$<TARGET_FILE:VirtualDissection>"
  SEGMENT_EXECUTABLE="$<TARGET_FILE:TubularSegment>")
add_dependencies(CommandSafetyTests tubular CylParam VirtualDissection TubularSegment)

add_test(NAME DependencyRule
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_dependency_rule.py ${PROJECT_SOURCE_DIR})
set_tests_properties(DependencyRule PROPERTIES LABELS unit)

add_test(NAME Python.CliDescription
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/Python/test_cli_description.py)
set_tests_properties(Python.CliDescription PROPERTIES SKIP_RETURN_CODE 77 LABELS python
  ENVIRONMENT "TUBULAR_CYLPARAM=$<TARGET_FILE:CylParam>;TUBULAR_VIRTUALDISSECTION=$<TARGET_FILE:VirtualDissection>;TUBULAR_SEGMENT=$<TARGET_FILE:TubularSegment>;TUBULAR_POLYPCANDIDATES=$<TARGET_FILE:PolypCandidates>;TUBULAR_COLONREGISTRATION=$<TARGET_FILE:ColonRegistration>;TUBULAR_COMMAND=$<TARGET_FILE:tubular>")

add_subdirectory(Workbench)

if(TUBULAR_BUILD_BENCHMARKS)
  add_subdirectory(Benchmarks)
endif()

add_test(NAME Python.Demo
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/Python/test_demo.py)
set_tests_properties(Python.Demo PROPERTIES SKIP_RETURN_CODE 77 LABELS python
  ENVIRONMENT "TUBULAR_COMMAND=$<TARGET_FILE:tubular>")

add_test(NAME Python.Api
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/Python/test_python_api.py)
set_tests_properties(Python.Api PROPERTIES SKIP_RETURN_CODE 77 LABELS python
  ENVIRONMENT "PYTHONPATH=${TUBULAR_PYTHON_DIR};TUBULAR_COMMAND=$<TARGET_FILE:tubular>")

add_test(NAME Python.ShapeModel
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/Python/test_ssm.py)
set_tests_properties(Python.ShapeModel PROPERTIES SKIP_RETURN_CODE 77 LABELS python TIMEOUT 600
  ENVIRONMENT "PYTHONPATH=${TUBULAR_PYTHON_DIR};TUBULAR_COMMAND=$<TARGET_FILE:tubular>")

add_test(NAME Hostile.Inputs
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/Hostile/test_hostile_inputs.py)
set_tests_properties(Hostile.Inputs PROPERTIES SKIP_RETURN_CODE 77 LABELS unit TIMEOUT 900
  ENVIRONMENT "TUBULAR_BUILD_DIR=${PROJECT_BINARY_DIR};TUBULAR_PYTHON_DIR=${TUBULAR_PYTHON_DIR};TUBULAR_COMMAND=$<TARGET_FILE:tubular>;TUBULAR_CYLPARAM=$<TARGET_FILE:CylParam>;TUBULAR_VIRTUALDISSECTION=$<TARGET_FILE:VirtualDissection>;TUBULAR_SEGMENT=$<TARGET_FILE:TubularSegment>;TUBULAR_SSM=$<TARGET_FILE:TubularSSM>")
