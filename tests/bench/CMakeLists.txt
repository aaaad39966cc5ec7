# Google Benchmark programs: speed is measured here, never asserted in tests.
find_package(benchmark CONFIG REQUIRED)
add_executable(planner_bench planner_bench.cc ratio_reporter.cc)
target_link_libraries(planner_bench PRIVATE shuttle::planner benchmark::benchmark)
