# Fault tests: real processes killed, signalled and faulted (label: fault).
add_executable(shuttle_execute_client execute_client.cc)
target_link_libraries(shuttle_execute_client PRIVATE shuttle::proto gRPC::grpc++)

shuttle_add_gtest(fault_test fault SOURCES fault_test.cc
  LIBS shuttle_server_process GTest::gtest_main)
target_compile_definitions(fault_test PRIVATE
  EXECUTE_CLIENT_PATH="$<TARGET_FILE:shuttle_execute_client>")
add_dependencies(fault_test shuttle_execute_client)

shuttle_add_gtest(fault_adversarial_test fault SOURCES adversarial_test.cc
  LIBS shuttle_server_process GTest::gtest_main)

# A real Python client idle against a real shuttled with short keepalive periods.
if(SHUTTLE_PYTHON AND SHUTTLE_PY_STUBS_DIR)
  add_test(NAME fault_python_idle_client
    COMMAND ${CMAKE_SOURCE_DIR}/tests/integration/with_server.sh $<TARGET_FILE:shuttled>
            --clock accelerated --config ${CMAKE_CURRENT_SOURCE_DIR}/keepalive-short.yaml
            -- ${SHUTTLE_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/python_idle_client.py -v)
  set_tests_properties(fault_python_idle_client PROPERTIES LABELS fault TIMEOUT 120
    ENVIRONMENT "SHUTTLE_PY_STUBS=${SHUTTLE_PY_STUBS_DIR}")
endif()
