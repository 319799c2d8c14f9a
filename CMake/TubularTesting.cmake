# Helpers for the project's tests.
#
# tubular_add_gtest(NAME <name> SOURCES <files...> LIBRARIES <targets...> [LABELS <labels...>]
#                   [TIMEOUT <seconds per test, default 300>])
# builds one GoogleTest executable and registers each of its tests with CTest.

if(TUBULAR_BUILD_TESTING)
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()

# Where the optional real data sets live: ../shared/data/real beside the source tree.
get_filename_component(TUBULAR_REAL_DATA_DIR "${CMAKE_CURRENT_LIST_DIR}/../../shared/data/real" ABSOLUTE)

function(tubular_add_gtest)
  cmake_parse_arguments(ARG "" "NAME;TIMEOUT" "SOURCES;LIBRARIES;LABELS" ${ARGN})
  add_executable(${ARG_NAME} ${ARG_SOURCES})
  target_link_libraries(${ARG_NAME} PRIVATE ${ARG_LIBRARIES} GTest::gtest GTest::gtest_main)
  target_include_directories(${ARG_NAME} PRIVATE ${PROJECT_SOURCE_DIR}/Testing/Support)
  target_compile_definitions(${ARG_NAME} PRIVATE
    TUBULAR_REAL_DATA_DIR="${TUBULAR_REAL_DATA_DIR}"
    TUBULAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    TUBULAR_BINARY_DIR="${PROJECT_BINARY_DIR}")
  set(labels ${ARG_LABELS})
  if(NOT labels)
    set(labels unit)
  endif()
  # Every test ends: one that hangs fails after its timeout (default 300 s) instead of holding
  # the run.
  set(timeout ${ARG_TIMEOUT})
  if(NOT timeout)
    set(timeout 300)
  endif()
  gtest_discover_tests(${ARG_NAME}
    PROPERTIES LABELS "${labels}" TIMEOUT ${timeout}
    DISCOVERY_TIMEOUT 60)
endfunction()
