# Fault tests: real processes killed, signalled and faulted (label: fault).
add_executable(shuttle_execute_client execute_client.cc)
target_link_libraries(shuttle_execute_client PRIVATE shuttle::proto gRPC::grpc++)
# The junk-request attacker, a process of its own (as an attacker is).
add_executable(shuttle_junk_client junk_client.cc)
target_compile_options(shuttle_junk_client PRIVATE ${SHUTTLE_WARNINGS})
target_link_libraries(shuttle_junk_client PRIVATE shuttle::proto gRPC::grpc++)

# What the attacks share: a background Execute, a timed Stop, raw calls, a
# freezable disk, a small disk, a memory cgroup, a TLS server with tokens.
add_library(shuttle_attack_support STATIC attack_support.cc)
target_include_directories(shuttle_attack_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(shuttle_attack_support PUBLIC shuttle_server_process GTest::gtest)
target_compile_definitions(shuttle_attack_support PRIVATE SHUTTLED_PATH="$<TARGET_FILE:shuttled>"
  SHUTTLECTL_PATH="$<TARGET_FILE:shuttlectl>")
add_dependencies(shuttle_attack_support shuttled shuttlectl)

shuttle_add_gtest(fault_test fault SOURCES fault_test.cc
  LIBS shuttle_server_process GTest::gtest_main)
target_compile_definitions(fault_test PRIVATE
  EXECUTE_CLIENT_PATH="$<TARGET_FILE:shuttle_execute_client>")
add_dependencies(fault_test shuttle_execute_client)

shuttle_add_gtest(fault_adversarial_test fault SOURCES adversarial_test.cc
  LIBS shuttle_attack_support GTest::gtest_main)

# Issue 29: Stop's path, exhaustion by any role, records that tell the truth.
shuttle_add_gtest(fault_stop_path_test fault SERIAL SOURCES stop_path_test.cc
  LIBS shuttle_attack_support GTest::gtest_main)
target_compile_definitions(fault_stop_path_test PRIVATE
  JUNK_CLIENT_PATH="$<TARGET_FILE:shuttle_junk_client>")
add_dependencies(fault_stop_path_test shuttle_junk_client)
shuttle_add_gtest(fault_exhaustion_test fault SERIAL SOURCES exhaustion_test.cc
  LIBS shuttle_attack_support GTest::gtest_main)
shuttle_add_gtest(fault_records_truth_test fault SOURCES records_truth_test.cc
  LIBS shuttle_attack_support GTest::gtest_main)

# A real Python client idle against a real shuttled with short keepalive periods.
if(SHUTTLE_PYTHON AND SHUTTLE_PY_STUBS_DIR)
  add_test(NAME fault_python_idle_client
    COMMAND ${CMAKE_SOURCE_DIR}/tests/integration/with_server.sh $<TARGET_FILE:shuttled>
            --clock accelerated --config ${CMAKE_CURRENT_SOURCE_DIR}/keepalive-short.yaml
            -- ${SHUTTLE_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/python_idle_client.py -v)
  set_tests_properties(fault_python_idle_client PROPERTIES LABELS fault TIMEOUT 120
    ENVIRONMENT "SHUTTLE_PY_STUBS=${SHUTTLE_PY_STUBS_DIR}")
endif()
