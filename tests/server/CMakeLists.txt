# Server unit tests: config, conversion, the ordered parallel chunks, the wire enums.
shuttle_add_gtest(server_config_test unit SOURCES config_test.cc
  LIBS shuttle_server_core GTest::gtest_main)
target_compile_definitions(server_config_test PRIVATE SHUTTLE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

shuttle_add_gtest(server_conversion_test unit SOURCES conversion_test.cc
  LIBS shuttle_server_core GTest::gtest_main)

shuttle_add_gtest(server_ordered_chunks_test unit SOURCES ordered_chunks_test.cc
  LIBS shuttle_server_core GTest::gtest_main)

shuttle_add_gtest(server_wire_enums_test unit SOURCES wire_enums_test.cc
  LIBS shuttle_server_core GTest::gtest_main)

shuttle_add_gtest(server_motor_files_test unit SOURCES motor_files_test.cc
  LIBS shuttle_server_core GTest::gtest_main)
