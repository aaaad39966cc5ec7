# Server unit tests, one program (one link against the server core): config,
# conversion, the ordered parallel chunks, the wire enums, motor files, gRPC
# statuses, auth on the credentials a call presents, the run store on a real
# SQLite file, and the steps of an Execute in-process (a virtual axis, a
# SQLite file).
shuttle_add_gtest(server_unit_test unit
  SOURCES config_test.cc conversion_test.cc ordered_chunks_test.cc wire_enums_test.cc
          motor_files_test.cc grpc_status_test.cc run_store_test.cc execution_test.cc auth_test.cc
          request_bytes_test.cc cycle_reducer_test.cc record_policy_test.cc stop_conditions_test.cc
          metrics_test.cc
  LIBS shuttle_server_core shuttle::hal_virtual shuttle::hal_clearpath GTest::gtest_main)
target_compile_definitions(server_unit_test PRIVATE SHUTTLE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_include_directories(server_unit_test PRIVATE ${CMAKE_SOURCE_DIR}/tests/support/include)

# Settings for every reachable rate, as a seeded property through the Plan
# use case: 200 cases here, --cases=N --seed=S by hand (property_main.cc).
shuttle_add_gtest(server_rate_settings_property_test unit
  SOURCES rate_settings_property_test.cc ${CMAKE_SOURCE_DIR}/tests/planner/property_main.cc
  LIBS shuttle_server_core shuttle_planner_test_support)
