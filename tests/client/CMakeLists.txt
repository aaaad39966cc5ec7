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
