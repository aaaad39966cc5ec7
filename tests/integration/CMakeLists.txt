# Integration tests: a real shuttled process, real gRPC over loopback sockets.
add_library(shuttle_test_protos STATIC grpc/health/v1/health.proto)
target_include_directories(shuttle_test_protos PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(shuttle_test_protos PUBLIC protobuf::libprotobuf gRPC::grpc++)
protobuf_generate(TARGET shuttle_test_protos LANGUAGE cpp
  IMPORT_DIRS ${CMAKE_CURRENT_SOURCE_DIR} PROTOC_OUT_DIR ${CMAKE_CURRENT_BINARY_DIR})
protobuf_generate(TARGET shuttle_test_protos LANGUAGE grpc
  GENERATE_EXTENSIONS .grpc.pb.h .grpc.pb.cc
  PLUGIN "protoc-gen-grpc=$<TARGET_FILE:gRPC::grpc_cpp_plugin>"
  IMPORT_DIRS ${CMAKE_CURRENT_SOURCE_DIR} PROTOC_OUT_DIR ${CMAKE_CURRENT_BINARY_DIR})

add_library(shuttle_server_process STATIC server_process.cc)
target_include_directories(shuttle_server_process PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
  ${CMAKE_SOURCE_DIR}/tests/support/include)
target_link_libraries(shuttle_server_process PUBLIC shuttle::proto gRPC::grpc++ GTest::gtest)
target_compile_definitions(shuttle_server_process PRIVATE SHUTTLED_PATH="$<TARGET_FILE:shuttled>")
add_dependencies(shuttle_server_process shuttled)

shuttle_add_gtest(integration_service_test integration SOURCES service_test.cc
  LIBS shuttle_server_process shuttle_test_protos shuttle::planner GTest::gtest_main)
# The generated health stubs must exist before the test compiles.
add_dependencies(integration_service_test shuttle_test_protos)

shuttle_add_gtest(integration_fleet_test integration SOURCES fleet_test.cc
  LIBS shuttle_server_process GTest::gtest_main)
target_compile_definitions(integration_fleet_test PRIVATE SHUTTLECTL_PATH="$<TARGET_FILE:shuttlectl>")
add_dependencies(integration_fleet_test shuttlectl)

shuttle_add_gtest(integration_recommendation_test integration SOURCES recommendation_test.cc
  LIBS shuttle_server_process GTest::gtest_main)
target_compile_definitions(integration_recommendation_test PRIVATE
  SHUTTLE_SOURCE_DIR="${CMAKE_SOURCE_DIR}" SHUTTLECTL_PATH="$<TARGET_FILE:shuttlectl>")
add_dependencies(integration_recommendation_test shuttlectl)

shuttle_add_gtest(integration_identify_test integration SOURCES identify_test.cc
  LIBS shuttle_server_process GTest::gtest_main)

shuttle_add_gtest(integration_plan_reports_test integration SOURCES plan_reports_test.cc
  LIBS shuttle_server_process GTest::gtest_main)

shuttle_add_gtest(integration_refusal_test integration SOURCES refusal_test.cc
  LIBS shuttle_server_process absl::strings GTest::gtest_main)

shuttle_add_gtest(integration_calibrate_test integration SOURCES calibrate_test.cc
  LIBS shuttle_server_process GTest::gtest_main)
target_compile_definitions(integration_calibrate_test PRIVATE SHUTTLECTL_PATH="$<TARGET_FILE:shuttlectl>")
add_dependencies(integration_calibrate_test shuttlectl)

# Issue 29, item 4: unknown enum values, Calibrate's options, quoted values.
shuttle_add_gtest(integration_refused_values_test integration SOURCES refused_values_test.cc
  LIBS shuttle_server_process GTest::gtest_main)

shuttle_add_gtest(integration_cycle_rows_test integration SOURCES cycle_rows_test.cc
  LIBS shuttle_server_process absl::strings GTest::gtest_main)
target_compile_definitions(integration_cycle_rows_test PRIVATE SHUTTLECTL_PATH="$<TARGET_FILE:shuttlectl>")
add_dependencies(integration_cycle_rows_test shuttlectl)

shuttle_add_gtest(integration_long_run_test integration SOURCES long_run_test.cc
  LIBS shuttle_server_process shuttle_server_core absl::strings GTest::gtest_main)
target_compile_definitions(integration_long_run_test PRIVATE SHUTTLECTL_PATH="$<TARGET_FILE:shuttlectl>")
add_dependencies(integration_long_run_test shuttlectl)

shuttle_add_gtest(integration_detached_run_test integration SOURCES detached_run_test.cc
  LIBS shuttle_server_process absl::strings GTest::gtest_main)
target_compile_definitions(integration_detached_run_test PRIVATE SHUTTLECTL_PATH="$<TARGET_FILE:shuttlectl>")
add_dependencies(integration_detached_run_test shuttlectl)

# The metrics scraped by a real Prometheus (Debian's, on loopback), the
# server driven through shuttlectl; bad metrics addresses and a hung scraper.
add_test(NAME integration_prometheus
  COMMAND ${SHUTTLE_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/prometheus_test.py
          $<TARGET_FILE:shuttled> $<TARGET_FILE:shuttlectl> -v)
set_tests_properties(integration_prometheus PROPERTIES LABELS integration TIMEOUT 180)
