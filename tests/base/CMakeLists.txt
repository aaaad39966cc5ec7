# shuttle::base: the field error every module reports with.
shuttle_add_gtest(base_field_error_test unit SOURCES field_error_test.cc
  LIBS shuttle::base GTest::gtest_main)
shuttle_add_gtest(base_bounded_file_test unit SOURCES bounded_file_test.cc
  LIBS shuttle::base GTest::gtest_main)
