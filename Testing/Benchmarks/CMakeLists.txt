# Benchmarks: separate executables, not part of the test run. scripts/benchmark.sh runs them.
add_executable(ConformalBenchmark ConformalBenchmark.cpp)
target_link_libraries(ConformalBenchmark PRIVATE TubularCore)
