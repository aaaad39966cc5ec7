# Fault tests: real processes killed, signalled and faulted (label: fault).
add_executable(shuttle_execute_client execute_client.cc)
target_link_libraries(shuttle_execute_client PRIVATE shuttle::proto gRPC::grpc++)

shuttle_add_gtest(fault_test fault SOURCES fault_test.cc
  LIBS shuttle_server_process GTest::gtest_main)
target_compile_definitions(fault_test PRIVATE
  EXECUTE_CLIENT_PATH="$<TARGET_FILE:shuttle_execute_client>")
add_dependencies(fault_test shuttle_execute_client)
