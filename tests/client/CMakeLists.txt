# Client tests: shuttlectl's units, formatting and requests (pure), and its
# call layer and command line against in-process fake Motion servers on free
# ports (real gRPC over a real socket). All `unit`.

# The fake Motion service and its in-process server.
add_library(shuttle_client_test_support STATIC fake_motion_server.cc)
target_include_directories(shuttle_client_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(shuttle_client_test_support PUBLIC shuttle::proto PRIVATE absl::strings)

shuttle_add_gtest(client_units_test unit SOURCES units_test.cc
  LIBS shuttle::cli_units GTest::gtest_main)
foreach(test_name format_test requests_test errors_test)
  shuttle_add_gtest(client_${test_name} unit SOURCES ${test_name}.cc
    LIBS shuttle::cli GTest::gtest_main)
endforeach()
foreach(test_name calls_test cli_test)
  shuttle_add_gtest(client_${test_name} unit SOURCES ${test_name}.cc
    LIBS shuttle::cli shuttle_client_test_support GTest::gtest_main)
endforeach()

# Python: the client package, its error decoding and plots against the fake
# server of python/fake_server.py (no shuttled needed); label `python`.
# SHUTTLE_PYTHON: a python3 with grpc, protobuf, matplotlib and numpy (the
# Debian packages; a python3 earlier on PATH may lack them).
if(NOT SHUTTLE_PYTHON)
  find_program(SHUTTLE_PATH_PYTHON3 NAMES python3)
  foreach(candidate /usr/bin/python3 ${SHUTTLE_PATH_PYTHON3})
    if(NOT EXISTS ${candidate})
      continue()
    endif()
    execute_process(COMMAND ${candidate} -c "import grpc, google.protobuf, matplotlib, numpy"
      RESULT_VARIABLE shuttle_python_probe OUTPUT_QUIET ERROR_QUIET)
    if(shuttle_python_probe EQUAL 0)
      set(SHUTTLE_PYTHON ${candidate} CACHE FILEPATH
        "python3 with grpc, protobuf, matplotlib and numpy, for client/python and its tests")
      break()
    endif()
  endforeach()
endif()
if(SHUTTLE_PYTHON AND TARGET shuttle_python_stubs)
  get_target_property(shuttle_proto_binary_dir shuttle_proto BINARY_DIR)
  set(SHUTTLE_PY_STUBS_DIR ${shuttle_proto_binary_dir}/python CACHE INTERNAL
    "the generated Python stubs (for tests that run client/python)")
  add_test(NAME client_python_fake_server_test
    COMMAND ${SHUTTLE_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/python/run_with_fake_server.py -v)
  set_tests_properties(client_python_fake_server_test PROPERTIES LABELS python TIMEOUT 300
    ENVIRONMENT "SHUTTLE_PY_STUBS=${SHUTTLE_PY_STUBS_DIR};MPLBACKEND=Agg")
  # The same client and plots against a real shuttled (accelerated clock).
  add_test(NAME client_python_real_server_test
    COMMAND ${CMAKE_SOURCE_DIR}/tests/integration/with_server.sh $<TARGET_FILE:shuttled>
            --clock accelerated -- ${SHUTTLE_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/python/test_client.py -v)
  set_tests_properties(client_python_real_server_test PROPERTIES LABELS python TIMEOUT 300
    ENVIRONMENT "SHUTTLE_PY_STUBS=${SHUTTLE_PY_STUBS_DIR};MPLBACKEND=Agg")
else()
  # deploy/install-deps.sh installs them: a test suite without them is incomplete.
  message(FATAL_ERROR "client: no python3 with grpc, protobuf, matplotlib and numpy (or no "
                      "stubs): run deploy/install-deps.sh")
endif()
