# Google Benchmark programs: speed is measured here, never asserted in tests.
find_package(benchmark CONFIG REQUIRED)
add_executable(planner_bench planner_bench.cc ratio_reporter.cc)
target_link_libraries(planner_bench PRIVATE shuttle::planner shuttle_reference_integrator
  benchmark::benchmark)

# The load generator (run it against a local shuttled; see its file comment).
find_package(CLI11 CONFIG REQUIRED)
add_executable(shuttle-load load_generator.cc)
target_link_libraries(shuttle-load PRIVATE shuttle::proto gRPC::grpc++ CLI11::CLI11)
# Its scrape comparison's fast part: a short round against a shuttled with
# metrics (the figures come from full runs: README "Metrics").
add_test(NAME load_scrape_smoke
  COMMAND ${CMAKE_SOURCE_DIR}/tests/integration/with_server.sh $<TARGET_FILE:shuttled>
          --metrics-listen 127.0.0.1:0 --
          sh -c "exec \"$0\" --target \"$SHUTTLE_TARGET\" --scrape \"$SHUTTLE_METRICS_URL\" --callers 4 --seconds 0.5 --rounds 1"
          $<TARGET_FILE:shuttle-load>)
set_tests_properties(load_scrape_smoke PROPERTIES LABELS integration TIMEOUT 120)

# The plan's reports, and a Plan with and without them.
add_executable(plan_reports_bench plan_reports_bench.cc)
target_link_libraries(plan_reports_bench PRIVATE shuttle_server_core benchmark::benchmark)
target_include_directories(plan_reports_bench PRIVATE ${CMAKE_SOURCE_DIR}/tests/support/include)

# The end-to-end sweep: a real shuttled and shuttlectl per grid size (see its
# file comment; the README's "Throughput" section).
add_executable(shuttle-sweep-bench sweep_bench.cc)
target_link_libraries(shuttle-sweep-bench PRIVATE CLI11::CLI11)
target_include_directories(shuttle-sweep-bench PRIVATE ${CMAKE_SOURCE_DIR}/tests/support/include)
# Its fast part runs in the test command (so it cannot rot): a 2,000-point
# grid both ways, every row counted; the figures are not checked.
add_test(NAME sweep_bench_smoke
  COMMAND shuttle-sweep-bench --shuttled $<TARGET_FILE:shuttled>
          --shuttlectl $<TARGET_FILE:shuttlectl> --points 2000 --baseline-max 2000)
set_tests_properties(sweep_bench_smoke PROPERTIES LABELS integration TIMEOUT 120)

# A long run's CPU and memory on the real-time clock (see its file comment;
# the README's "Long runs"). Its fast part runs in the test command: 20 s in
# 5 s intervals; the figures are not checked.
add_executable(shuttle-long-run-bench long_run_bench.cc)
target_link_libraries(shuttle-long-run-bench PRIVATE CLI11::CLI11)
target_include_directories(shuttle-long-run-bench PRIVATE ${CMAKE_SOURCE_DIR}/tests/support/include)
add_test(NAME long_run_bench_smoke
  COMMAND shuttle-long-run-bench --shuttled $<TARGET_FILE:shuttled>
          --shuttlectl $<TARGET_FILE:shuttlectl> --minutes 0.25 --interval 5)
set_tests_properties(long_run_bench_smoke PROPERTIES LABELS integration TIMEOUT 120)
