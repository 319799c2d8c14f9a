# Benchmarks: separate executables, not part of the test run. scripts/benchmark.sh runs them.
add_executable(ConformalBenchmark ConformalBenchmark.cpp)
target_link_libraries(ConformalBenchmark PRIVATE TubularCore)

add_executable(StretchBenchmark StretchBenchmark.cpp)
target_link_libraries(StretchBenchmark PRIVATE TubularCore)

add_executable(DissectionBenchmark DissectionBenchmark.cpp)
target_link_libraries(DissectionBenchmark PRIVATE VirtualDissectionLogic)

add_executable(SegmentationBenchmark SegmentationBenchmark.cpp)
target_link_libraries(SegmentationBenchmark PRIVATE TubularCore VTK::FiltersCore)

add_executable(CommandBenchmark CommandBenchmark.cpp)
target_link_libraries(CommandBenchmark PRIVATE TubularCore)
target_include_directories(CommandBenchmark PRIVATE ${PROJECT_SOURCE_DIR}/Testing/Support)
target_compile_definitions(CommandBenchmark PRIVATE TUBULAR_COMMAND="$<TARGET_FILE:tubular>")
add_dependencies(CommandBenchmark tubular)

add_executable(SSMBenchmark SSMBenchmark.cpp)
target_link_libraries(SSMBenchmark PRIVATE TubularSSMLogic)
target_include_directories(SSMBenchmark PRIVATE ${PROJECT_SOURCE_DIR}/Testing/Support)
target_compile_definitions(SSMBenchmark PRIVATE TUBULAR_COMMAND="$<TARGET_FILE:tubular>")
add_dependencies(SSMBenchmark tubular)

add_executable(PlatesBenchmark PlatesBenchmark.cpp)
target_link_libraries(PlatesBenchmark PRIVATE TubularCore)
target_include_directories(PlatesBenchmark PRIVATE ${PROJECT_SOURCE_DIR}/Testing/Support)
target_compile_definitions(PlatesBenchmark PRIVATE TUBULAR_COMMAND="$<TARGET_FILE:tubular>")
add_dependencies(PlatesBenchmark tubular)

add_executable(GroupTestsBenchmark GroupTestsBenchmark.cpp)
target_link_libraries(GroupTestsBenchmark PRIVATE TubularCore)

add_executable(WorkbenchBenchmark WorkbenchBenchmark.cxx)
target_link_libraries(WorkbenchBenchmark PRIVATE TubularWorkbenchLib)
add_dependencies(WorkbenchBenchmark TubularWorkbench)

add_executable(RepairBenchmark RepairBenchmark.cpp)
target_link_libraries(RepairBenchmark PRIVATE TubularCore)
target_include_directories(RepairBenchmark PRIVATE ${PROJECT_SOURCE_DIR}/Testing/Support)
target_compile_definitions(RepairBenchmark PRIVATE TUBULAR_COMMAND="$<TARGET_FILE:tubular>")
add_dependencies(RepairBenchmark tubular)

add_executable(PolypBenchmark PolypBenchmark.cpp)
target_link_libraries(PolypBenchmark PRIVATE TubularCore)
target_include_directories(PolypBenchmark PRIVATE ${PROJECT_SOURCE_DIR}/Testing/Support)
target_compile_definitions(PolypBenchmark PRIVATE TUBULAR_COMMAND="$<TARGET_FILE:tubular>")
add_dependencies(PolypBenchmark tubular)


add_executable(RegistrationBenchmark RegistrationBenchmark.cpp)
target_link_libraries(RegistrationBenchmark PRIVATE TubularCore)
target_include_directories(RegistrationBenchmark PRIVATE ${PROJECT_SOURCE_DIR}/Testing/Support)
target_compile_definitions(RegistrationBenchmark PRIVATE TUBULAR_COMMAND="$<TARGET_FILE:tubular>")
add_dependencies(RegistrationBenchmark tubular)
